// Tests for field I/O (raw, NRRD), atomic file writing and PNG output.
#include <sys/resource.h>

#include <algorithm>
#include <catch2/catch.hpp>

#include "test_bytes.h"
#include <csignal>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "core/error.h"
#include "converter/field_io.h"
#include "render/png_write.h"

namespace fs = std::filesystem;
using Catch::Contains;

namespace {

// A fresh directory per test, removed afterwards, so tests never see each other's files.
struct TempDir {
    fs::path path;
    TempDir() {
        std::random_device rd;
        path = fs::temp_directory_path() / ("pvcast-io-test-" + std::to_string(rd()) + std::to_string(rd()));
        fs::create_directories(path);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    std::string file(const std::string& name) const { return (path / name).string(); }
    std::set<std::string> list() const {
        std::set<std::string> names;
        for (const auto& e : fs::directory_iterator(path)) names.insert(e.path().filename().string());
        return names;
    }
};

using pvtest::bytesOf;
using pvtest::readBytes;
using pvtest::writeBytes;

pv::Grid sampleGrid(pv::Dims dims, int comps) {
    pv::Lattice l{dims, {0.1, -2.5, 1.0 / 3.0}, {0.1, 0.25, 2.0 / 3.0}};
    pv::Grid g(l, comps);
    for (std::size_t i = 0; i < g.data.size(); ++i) g.data[i] = float(std::sin(double(i) * 0.7) * 1e3) + 1e-7f * float(i);
    return g;
}

void requireSameGrid(const pv::Grid& a, const pv::Grid& b) {
    REQUIRE(a.dims() == b.dims());
    REQUIRE(a.components == b.components);
    REQUIRE(a.lattice.origin == b.lattice.origin);
    REQUIRE(a.lattice.spacing == b.lattice.spacing);
    REQUIRE(a.data.size() == b.data.size());
    REQUIRE(std::memcmp(a.data.data(), b.data.data(), a.data.size() * sizeof(float)) == 0);
}

pv::RawOptions rawOptions(pv::Dims dims, int comps) {
    pv::RawOptions o;
    o.dims = dims;
    o.components = comps;
    o.haveDims = true;
    return o;
}

}  // namespace

TEST_CASE("raw round trip is exact", "[io]") {
    TempDir dir;
    pv::Grid g = sampleGrid({4, 3, 2}, 3);
    pv::writeRaw(dir.file("f.raw"), g);
    REQUIRE(fs::file_size(dir.file("f.raw")) == 4 * 3 * 2 * 3 * 4);
    pv::RawOptions o = rawOptions({4, 3, 2}, 3);
    o.origin = g.lattice.origin;
    o.spacing = g.lattice.spacing;
    requireSameGrid(pv::readRaw(dir.file("f.raw"), o), g);
    requireSameGrid(pv::readField(dir.file("f.raw"), o), g);
    REQUIRE(dir.list() == std::set<std::string>{"f.raw"});
}

TEST_CASE("raw input errors", "[io]") {
    TempDir dir;
    const std::string path = dir.file("x.raw");
    writeBytes(path, std::string(1000, '\0'));
    SECTION("truncated") {
        REQUIRE_THROWS_WITH(pv::readRaw(path, rawOptions({16, 16, 16}, 3)),
                            Contains("has 1000 bytes") && Contains("16 16 16") && Contains("49152") &&
                                Contains("truncated"));
    }
    SECTION("too long") {
        REQUIRE_THROWS_AS(pv::readRaw(path, rawOptions({4, 4, 4}, 3)), pv::Error);
        REQUIRE_THROWS_WITH(pv::readRaw(path, rawOptions({4, 4, 4}, 3)), Contains("768") && Contains("too long"));
    }
    SECTION("missing file") {
        REQUIRE_THROWS_AS(pv::readRaw(dir.file("nope.raw"), rawOptions({4, 4, 4}, 3)), pv::Error);
        REQUIRE_THROWS_WITH(pv::readRaw(dir.file("nope.raw"), rawOptions({4, 4, 4}, 3)),
                            Contains("cannot open") && Contains("nope.raw") && Contains("No such file"));
    }
    SECTION("missing dims") {
        REQUIRE_THROWS_AS(pv::readField(path, pv::RawOptions{}), pv::Error);
        REQUIRE_THROWS_WITH(pv::readField(path, pv::RawOptions{}), Contains("needs --dims NX NY NZ"));
    }
}

TEST_CASE("NRRD detached round trip is exact", "[io]") {
    TempDir dir;
    for (int comps : {3, 1}) {
        pv::Grid g = sampleGrid({5, 4, 3}, comps);
        pv::writeNrrd(dir.file("f.nhdr"), g);
        REQUIRE(dir.list() == std::set<std::string>{"f.nhdr", "f.raw"});
        REQUIRE_THAT(readBytes(dir.file("f.nhdr")), Contains("data file: f.raw"));
        requireSameGrid(pv::readNrrd(dir.file("f.nhdr")), g);
        requireSameGrid(pv::readField(dir.file("f.nhdr"), pv::RawOptions{}), g);
    }
}

TEST_CASE("NRRD attached round trip is exact", "[io]") {
    TempDir dir;
    pv::Grid g = sampleGrid({3, 4, 5}, 3);
    g.lattice.origin = {-1e-9, 12345.678901234567, 7.0};
    g.lattice.spacing = {1e-3, 0.1 + 0.2, 3.0};
    pv::writeNrrd(dir.file("f.nrrd"), g);
    REQUIRE(dir.list() == std::set<std::string>{"f.nrrd"});
    requireSameGrid(pv::readNrrd(dir.file("f.nrrd")), g);
}

TEST_CASE("NRRD big-endian attached float input", "[io]") {
    TempDir dir;
    std::vector<float> v{1.5f, -2.f, 3.25f, 4.f, 5.f, 6.f, 7.f, -8.125f};
    std::string header =
        "NRRD0005\n# hand written\ntype: float\ndimension: 3\nsizes: 2 2 2\nendian: big\nencoding: raw\n"
        "spacings: 0.5 1 2\nspace origin: (1, 2, 3)\nkey:=value\n\n";
    writeBytes(dir.file("be.nrrd"), header + bytesOf(v, true));
    pv::Grid g = pv::readNrrd(dir.file("be.nrrd"));
    REQUIRE(g.components == 1);
    REQUIRE(g.dims() == pv::Dims{2, 2, 2});
    REQUIRE(g.lattice.spacing == pv::Vec3d{0.5, 1, 2});
    REQUIRE(g.lattice.origin == pv::Vec3d{1, 2, 3});
    REQUIRE(g.data == v);
}

TEST_CASE("NRRD detached double input with data file relative to the header", "[io]") {
    TempDir dir;
    fs::create_directories(dir.path / "hdr");
    fs::create_directories(dir.path / "data");
    std::vector<double> v(3 * 2 * 2 * 3);
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = double(i) * 0.5 - 3.0;
    writeBytes(dir.file("data/d.raw"), bytesOf(v, false));
    for (const char* field : {"data file", "datafile"}) {
        writeBytes(dir.file("hdr/d.nhdr"),
                   std::string("NRRD0004\r\ntype: double\r\ndimension: 4\r\nsizes: 3 2 2 3\r\n"
                               "kinds: 3-vector domain domain domain\r\nendian: little\r\nencoding: raw\r\n"
                               "space dimension: 3\r\nspace origin: (1,2,3)\r\n"
                               "space directions: none (2,0,0) (0, 3, 0) (0,0,4)\r\n") +
                       field + ": ../data/d.raw\r\n");
        pv::Grid g = pv::readNrrd(dir.file("hdr/d.nhdr"));
        REQUIRE(g.components == 3);
        REQUIRE(g.dims() == pv::Dims{2, 2, 3});
        REQUIRE(g.lattice.origin == pv::Vec3d{1, 2, 3});
        REQUIRE(g.lattice.spacing == pv::Vec3d{2, 3, 4});
        for (std::size_t i = 0; i < v.size(); ++i) REQUIRE(g.data[i] == float(v[i]));
    }
}

TEST_CASE("NRRD input errors", "[io]") {
    TempDir dir;
    const std::string hdr = dir.file("e.nhdr");
    const std::string good = "type: float\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\n";
    writeBytes(dir.file("e.raw"), std::string(32, '\0'));
    auto attempt = [&](const std::string& text) {
        writeBytes(hdr, text);
        return pv::readNrrd(hdr);
    };
    REQUIRE_NOTHROW(attempt("NRRD0004\n" + good + "data file: e.raw\n"));
    SECTION("truncated data file") {
        writeBytes(dir.file("e.raw"), std::string(31, '\0'));
        REQUIRE_THROWS_AS(attempt("NRRD0004\n" + good + "data file: e.raw\n"), pv::Error);
        REQUIRE_THROWS_WITH(attempt("NRRD0004\n" + good + "data file: e.raw\n"),
                            Contains("31 bytes") && Contains("32") && Contains("truncated"));
    }
    SECTION("truncated attached data") {
        writeBytes(dir.file("a.nrrd"), "NRRD0004\n" + good + "\n" + std::string(20, '\0'));
        REQUIRE_THROWS_WITH(pv::readNrrd(dir.file("a.nrrd")), Contains("truncated"));
    }
    SECTION("wrong magic") {
        REQUIRE_THROWS_WITH(attempt("NRRX0004\n" + good + "data file: e.raw\n"), Contains("is not a NRRD file"));
        REQUIRE_THROWS_WITH(attempt("hello\n"), Contains("not a NRRD file"));
        REQUIRE_THROWS_WITH(attempt("NRRD0009\n" + good), Contains("unsupported NRRD version"));
    }
    SECTION("unsupported encoding") {
        REQUIRE_THROWS_AS(attempt("NRRD0004\n" + good + "encoding: bzip2\ndata file: e.raw\n"), pv::Error);
        REQUIRE_THROWS_WITH(attempt("NRRD0004\n" + good + "encoding: bzip2\ndata file: e.raw\n"),
                            Contains("unsupported NRRD encoding 'bzip2'"));
    }
    SECTION("missing or unknown fields") {
        REQUIRE_THROWS_WITH(attempt("NRRD0004\ntype: float\ndimension: 3\nendian: little\nencoding: raw\n"
                                    "data file: e.raw\n"),
                            Contains("no 'sizes:' line"));
        REQUIRE_THROWS_WITH(attempt("NRRD0004\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\n"
                                    "data file: e.raw\n"),
                            Contains("no 'type:' line"));
        REQUIRE_THROWS_WITH(attempt("NRRD0004\n" + good + "type: quaternion\ndata file: e.raw\n"),
                            Contains("unknown NRRD type 'quaternion'"));
        REQUIRE_THROWS_WITH(attempt("NRRD0004\n" + good + "type: short\ndata file: e.raw\n"),
                            Contains("unsupported NRRD type 'short'"));
        REQUIRE_THROWS_WITH(attempt("NRRD0004\n" + good + "dimension: 2\nsizes: 4 4\ndata file: e.raw\n"),
                            Contains("dimension 2"));
    }
    SECTION("non-axis-aligned directions") {
        REQUIRE_THROWS_WITH(attempt("NRRD0004\n" + good +
                                    "space directions: (1,0.5,0) (0,1,0) (0,0,1)\ndata file: e.raw\n"),
                            Contains("not axis-aligned"));
    }
    SECTION("missing data file") {
        REQUIRE_THROWS_WITH(attempt("NRRD0004\n" + good + "data file: gone.raw\n"),
                            Contains("cannot open") && Contains("gone.raw"));
    }
}

TEST_CASE("NaN and Inf input is refused with the count", "[io]") {
    TempDir dir;
    pv::Grid g = sampleGrid({2, 2, 2}, 3);
    g.data[1] = std::numeric_limits<float>::quiet_NaN();
    g.data[5] = std::numeric_limits<float>::infinity();
    g.data[7] = std::numeric_limits<float>::quiet_NaN();
    pv::writeRaw(dir.file("n.raw"), g);
    pv::writeNrrd(dir.file("n.nhdr"), g);
    REQUIRE_THROWS_WITH(pv::readField(dir.file("n.raw"), rawOptions({2, 2, 2}, 3)),
                        Contains("contains 3 NaN/Inf values; refusing"));
    REQUIRE_THROWS_WITH(pv::readField(dir.file("n.nhdr"), pv::RawOptions{}), Contains("contains 3 NaN/Inf"));
}

TEST_CASE("AtomicFile only publishes committed files", "[io]") {
    TempDir dir;
    const std::string target = dir.file("out.bin");
    SECTION("no commit leaves nothing") {
        {
            pv::AtomicFile f(target);
            f.write("hello", 5);
            REQUIRE(fs::exists(f.tempPath()));
            REQUIRE_FALSE(fs::exists(target));
        }
        REQUIRE(dir.list().empty());
    }
    SECTION("commit publishes and replaces") {
        pv::writeFileAtomically(target, "first");
        pv::writeFileAtomically(target, "second");
        REQUIRE(readBytes(target) == "second");
        REQUIRE(dir.list() == std::set<std::string>{"out.bin"});
    }
    SECTION("unwritable directory throws and leaves nothing") {
        REQUIRE_THROWS_WITH(pv::AtomicFile(dir.file("missing/out.bin")),
                            Contains("cannot write '" + dir.file("missing/out.bin") + "'") && Contains("No such file"));
        REQUIRE_THROWS_WITH(pv::writeFileAtomically(dir.file("missing/out.bin"), "x"),
                            Contains("cannot write '" + dir.file("missing/out.bin") + "'") &&
                                Contains("No such file or directory"));
        REQUIRE(dir.list().empty());
    }
    SECTION("a write error (file size limit standing in for a full disk) is detected") {
        // RLIMIT_FSIZE makes write() fail with EFBIG like ENOSPC would; restore it before asserting.
        rlimit old{};
        REQUIRE(getrlimit(RLIMIT_FSIZE, &old) == 0);
        auto oldHandler = std::signal(SIGXFSZ, SIG_IGN);
        rlimit small = old;
        small.rlim_cur = 4096;
        std::string message;
        if (setrlimit(RLIMIT_FSIZE, &small) == 0) {
            try {
                pv::writeFileAtomically(target, std::string(1 << 20, 'x'));
            } catch (const pv::Error& e) {
                message = e.what();
            }
            setrlimit(RLIMIT_FSIZE, &old);
        }
        std::signal(SIGXFSZ, oldHandler);
        REQUIRE_THAT(message, Contains("cannot write '" + target + "'"));
        REQUIRE(dir.list().empty());
    }
}

TEST_CASE("PNG round trip is exact", "[io]") {
    TempDir dir;
    const int w = 7, h = 5;
    std::vector<std::uint8_t> rgba(std::size_t(w) * h * 4);
    for (std::size_t i = 0; i < rgba.size(); ++i) rgba[i] = std::uint8_t(i * 37 + (i >> 3));
    rgba[3] = 0;  // a fully transparent pixel must keep its colour bytes
    pv::writePng(dir.file("img.png"), w, h, rgba);
    REQUIRE(dir.list() == std::set<std::string>{"img.png"});
    int rw = 0, rh = 0;
    REQUIRE(pv::readPng(dir.file("img.png"), rw, rh) == rgba);
    REQUIRE(rw == w);
    REQUIRE(rh == h);

    REQUIRE_THROWS_WITH(pv::writePng(dir.file("bad.png"), w, h, std::vector<std::uint8_t>(10)), Contains("RGBA needs 140"));
    writeBytes(dir.file("not.png"), "definitely not a png");
    REQUIRE_THROWS_WITH(pv::readPng(dir.file("not.png"), rw, rh), Contains("not a PNG"));
    REQUIRE_THROWS_WITH(pv::writePng(dir.file("missing/img.png"), w, h, rgba),
                        Contains("cannot write '" + dir.file("missing/img.png") + "'") && Contains("No such file"));
}
