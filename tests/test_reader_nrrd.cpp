// NRRD reader tests: detached and attached, raw and gzip, float and double, and every kind of bad header.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "converter/field_io.h"
#include "converter/volume_reader.h"
#include "core/error.h"
#include "reader_fixtures.h"

namespace fs = std::filesystem;
using Catch::Contains;
using namespace readertest;

// ---- NRRD ----------------------------------------------------------------------------------------

TEST_CASE("NRRD gzip, detached and attached, float and double, either endian", "[readers]") {
    TempDir dir;
    const std::vector<double> v = sampleValues(3 * 4 * 3 * 5);
    const std::string geometry =
        "dimension: 4\nsizes: 3 4 3 5\nkinds: vector domain domain domain\nspace dimension: 3\n"
        "space origin: (1,2,3)\nspace directions: none (0.5,0,0) (0,2,0) (0,0,4)\n";
    for (bool big : {false, true})
        for (bool f64 : {false, true}) {
            const std::string data = f64 ? bytesOf(v, big) : bytesOf(std::vector<float>(v.begin(), v.end()), big);
            const std::string header = std::string("NRRD0005\ntype: ") + (f64 ? "double" : "float") + "\n" + geometry +
                                       "encoding: gzip\nendian: " + (big ? "big" : "little") + "\n";
            writeBytes(dir.file("d.raw.gz"), gzipOf(data));
            writeBytes(dir.file("d.nhdr"), header + "data file: d.raw.gz\n");
            writeBytes(dir.file("a.nrrd"), header + "\n" + gzipOf(data));
            for (const char* name : {"d.nhdr", "a.nrrd"}) {
                auto r = pv::openVolume(dir.file(name), pv::ReaderOptions{});
                REQUIRE_THAT(r->description(), Contains("NRRD") && Contains("gzip"));
                const pv::Grid g = pv::readVolume(*r);
                REQUIRE(g.dims() == pv::Dims{4, 3, 5});
                REQUIRE(g.lattice.spacing == pv::Vec3d{0.5, 2, 4});
                REQUIRE(g.lattice.origin == pv::Vec3d{1, 2, 3});
                REQUIRE(g.data == std::vector<float>(v.begin(), v.end()));
                requireSlicesMatchWhole(dir.file(name), pv::ReaderOptions{});
                requireSlicesMatchWhole(dir.file(name), pv::ReaderOptions{});
            }
        }
    SECTION("concatenated gzip members, 'gz' spelling, byte skip inside the decompressed data") {
        const std::string data = bytesOf(std::vector<float>(v.begin(), v.end()), false);
        const std::string skipped = std::string(7, 'x') + data;
        writeBytes(dir.file("m.raw.gz"), gzipOf(skipped.substr(0, 100)) + gzipOf(skipped.substr(100)));
        writeBytes(dir.file("m.nhdr"), "NRRD0004\ntype: float\n" + geometry +
                                           "encoding: gz\nendian: little\nbyte skip: 7\ndata file: m.raw.gz\n");
        REQUIRE(pv::readNrrd(dir.file("m.nhdr")).data == std::vector<float>(v.begin(), v.end()));
        requireSlicesMatchWhole(dir.file("m.nhdr"), pv::ReaderOptions{});
    }
}

TEST_CASE("NRRD raw and gzip input errors", "[readers]") {
    TempDir dir;
    const std::string good = "NRRD0004\ntype: float\ndimension: 3\nsizes: 4 4 4\nendian: little\n";
    const std::string data = bytesOf(std::vector<float>(64, 1.5f), false);
    auto open = [&](const std::string& header, const std::string& payload) {
        writeBytes(dir.file("e.nhdr"), header + "data file: e.dat\n");
        writeBytes(dir.file("e.dat"), payload);
        return pv::readVolume(*pv::openVolume(dir.file("e.nhdr"), pv::ReaderOptions{}));
    };
    REQUIRE(open(good + "encoding: gzip\n", gzipOf(data)).data == std::vector<float>(64, 1.5f));
    SECTION("corrupt gzip data") {
        std::string z = gzipOf(data);
        for (std::size_t i = 12; i < z.size() - 8; ++i) z[i] = char(z[i] ^ 0x55);
        REQUIRE_THROWS_WITH(open(good + "encoding: gzip\n", z), Contains("corrupt"));
        REQUIRE_THROWS_WITH(open(good + "encoding: gzip\n", std::string(32, '\0')), Contains("corrupt compressed data"));
    }
    SECTION("truncated gzip data") {
        const std::string z = gzipOf(data);
        REQUIRE_THROWS_WITH(open(good + "encoding: gzip\n", z.substr(0, z.size() / 2)),
                            Contains("e.dat") && Contains("truncated"));
        REQUIRE_THROWS_WITH(open(good + "encoding: gzip\n", ""), Contains("truncated"));
    }
    SECTION("gzip data too small for the sizes is refused before inflating") {
        REQUIRE_THROWS_WITH(open("NRRD0004\ntype: float\ndimension: 3\nsizes: 1000 1000 1000\nendian: little\n"
                                 "encoding: gzip\n",
                                 gzipOf("tiny")),
                            Contains("cannot hold") && Contains("truncated"));
    }
    SECTION("hostile sizes and spacings") {
        REQUIRE_THROWS_WITH(open("NRRD0004\ntype: float\ndimension: 3\nsizes: 4 -4 4\nendian: little\nencoding: raw\n",
                                 data),
                            Contains("NRRD size -4 is out of range"));
        REQUIRE_THROWS_WITH(open("NRRD0004\ntype: float\ndimension: 3\nsizes: 4 0 4\nendian: little\nencoding: raw\n",
                                 data),
                            Contains("out of range"));
        REQUIRE_THROWS_WITH(open("NRRD0004\ntype: float\ndimension: 3\nsizes: 99999 99999 99999\nendian: little\n"
                                 "encoding: raw\n",
                                 data),
                            Contains("refusing"));
        REQUIRE_THROWS_WITH(open(good + "encoding: raw\nspacings: 1 0 1\n", data), Contains("spacing along axis 1 is 0"));
        REQUIRE_THROWS_WITH(open("NRRD0004\ntype: float\ndimension: 4\nsizes: 2000000000 4 4 4\nendian: little\n"
                                 "encoding: raw\n",
                                 data),
                            Contains("out of range"));
    }
    SECTION("other encodings and dims that do not match the data") {
        REQUIRE_THROWS_WITH(open(good + "encoding: bzip2\n", data), Contains("unsupported NRRD encoding 'bzip2'"));
        REQUIRE_THROWS_WITH(open(good + "encoding: raw\n", data.substr(4)), Contains("252 bytes") && Contains("truncated"));
        REQUIRE_THROWS_WITH(open(good + "encoding: gzip\nbyte skip: -1\n", gzipOf(data)), Contains("byte skip: -1"));
        writeBytes(dir.file("binary.nrrd"), std::string(70000, '\x01'));
        REQUIRE_THROWS_WITH(pv::openVolume(dir.file("binary.nrrd"), pv::ReaderOptions{}), Contains("not a NRRD file"));
    }
}

