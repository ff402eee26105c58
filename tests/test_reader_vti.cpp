// VTK XML ImageData reader errors: geometry, structure, truncation, corrupt and lying compressed data.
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

// ---- VTK XML errors --------------------------------------------------------------------------------

TEST_CASE("VTK XML ImageData errors", "[readers]") {
    TempDir dir;
    auto openPatched = [&](const std::string& name, const std::string& from, const std::string& to,
                           const std::string& array = "velocity") {
        return pv::readVolume(*pv::openVolume(patchedFixture(dir, name, from, to), arrayOpts(array)));
    };
    const std::string identity = "Direction=\"1 0 0 0 1 0 0 0 1\"";
    SECTION("geometry") {
        REQUIRE_THROWS_WITH(openPatched("appended_raw.vti", identity, "Direction=\"0 1 0 1 0 0 0 0 1\""),
                            Contains("not axis-aligned"));
        REQUIRE_THROWS_WITH(openPatched("appended_raw.vti", identity, "Direction=\"-1 0 0 0 1 0 0 0 1\""),
                            Contains("not axis-aligned"));
        // A diagonal positive Direction scales the spacing.
        const pv::Grid g = openPatched("appended_raw.vti", identity, "Direction=\"2 0 0 0 1 0 0 0 1\"");
        REQUIRE(g.lattice.spacing == pv::Vec3d{1, 0.25, 2});
        REQUIRE_THROWS_WITH(openPatched("appended_raw.vti", "Spacing=\"0.5 0.25 2\"", "Spacing=\"0.5 0 2\""),
                            Contains("spacing along axis 1 is 0"));
        REQUIRE_THROWS_WITH(openPatched("ascii.vti", "WholeExtent=\"0 4 0 3 0 2\"", "WholeExtent=\"0 4 3 0 0 2\""),
                            Contains("WholeExtent"));
        REQUIRE_THROWS_WITH(
            openPatched("ascii.vti", "WholeExtent=\"0 4 0 3 0 2\"", "WholeExtent=\"0 99999 0 99999 0 99999\""),
            Contains("differs from WholeExtent"));
        REQUIRE_THROWS_WITH(openPatched("ascii.vti", "<Piece Extent=\"0 4 0 3 0 2\"", "<Piece Extent=\"0 99999 0 99999 0 99999\""),
                            Contains("differs from WholeExtent"));
    }
    SECTION("absurd extents are refused before allocating") {
        std::string s = readBytes(fixture("ascii.vti"));
        for (std::size_t at; (at = s.find("0 4 0 3 0 2")) != std::string::npos;) s.replace(at, 11, "0 99999 0 99999 0 99999");
        writeBytes(dir.file("huge.vti"), s);
        REQUIRE_THROWS_WITH(pv::openVolume(dir.file("huge.vti"), arrayOpts("velocity")), Contains("refusing"));
    }
    SECTION("file kinds and structure") {
        REQUIRE_THROWS_WITH(openPatched("ascii.vti", "type=\"ImageData\"", "type=\"UnstructuredGrid\""),
                            Contains("unsupported VTK XML file type 'UnstructuredGrid'"));
        REQUIRE_THROWS_WITH(openPatched("ascii.vti", "</Piece>", "</Piece><Piece></Piece>"), Contains("2 pieces"));
        REQUIRE_THROWS_WITH(openPatched("ascii.vti", "</PointData>", "</PointDat>"), Contains("XML error"));
        REQUIRE_THROWS_WITH(openPatched("ascii.vti", "<VTKFile", "<!DOCTYPE x [<!ENTITY a \"b\">]><VTKFile"),
                            Contains("DOCTYPE"));
        REQUIRE_THROWS_WITH(openPatched("appended_raw_zlib.vti", "vtkZLibDataCompressor", "vtkLZ4DataCompressor"),
                            Contains("compressor 'vtkLZ4DataCompressor' is not supported"));
        REQUIRE_THROWS_WITH(openPatched("ascii.vti", "type=\"Float32\"", "type=\"Int32\""),
                            Contains("'velocity' has 3 components of type Int32"));
        REQUIRE_THROWS_WITH(openPatched("ascii.vti", "format=\"ascii\"", "format=\"hex\""), Contains("unknown format 'hex'"));
    }
    SECTION("truncated files") {
        const std::string s = readBytes(fixture("appended_raw.vti"));
        writeBytes(dir.file("cut.vti"), s.substr(0, appendedStart(s) + 100));
        REQUIRE_THROWS_WITH(pv::openVolume(dir.file("cut.vti"), arrayOpts("velocity")), Contains("truncated"));
        REQUIRE_THROWS_WITH(pv::openVolume(dir.file("cut.vti"), arrayOpts("other")), Contains("truncated"));
        const std::string z = readBytes(fixture("appended_raw_zlib_blocks.vti"));
        writeBytes(dir.file("cutz.vti"), z.substr(0, appendedStart(z) + 60));
        REQUIRE_THROWS_WITH(pv::openVolume(dir.file("cutz.vti"), arrayOpts("velocity")), Contains("truncated"));
        const std::string b = readBytes(fixture("binary.vti"));
        const std::size_t data = b.find("format=\"binary\"");
        writeBytes(dir.file("cutb.vti"), b.substr(0, b.find('>', data) + 80));
        REQUIRE_THROWS_AS(pv::openVolume(dir.file("cutb.vti"), arrayOpts("velocity")), pv::Error);
        const std::string a = readBytes(fixture("ascii.vti"));
        std::string shortAscii = a;
        const std::size_t first = a.find('>', a.find("format=\"ascii\"")) + 1;
        shortAscii.erase(first, 40);  // drop the first few numbers
        writeBytes(dir.file("short.vti"), shortAscii);
        REQUIRE_THROWS_WITH(pv::readVolume(*pv::openVolume(dir.file("short.vti"), arrayOpts("velocity"))),
                            Contains("truncated"));
    }
    SECTION("corrupt compressed and encoded data") {
        // Break the zlib header of the first block: inflating it must fail loudly, not return garbage.
        std::string s = readBytes(fixture("appended_raw_zlib_blocks.vti"));
        const std::size_t z = s.find("x^", appendedStart(s));
        REQUIRE(z != std::string::npos);
        s[z + 1] = 'x';
        writeBytes(dir.file("bad.vti"), s);
        REQUIRE_THROWS_WITH(pv::readVolume(*pv::openVolume(dir.file("bad.vti"), arrayOpts("velocity"))),
                            Contains("corrupt zlib data in block 0"));
        REQUIRE_THROWS_WITH(openPatched("binary.vti", "AAAA", "AA*A"), Contains("invalid character in base64"));
    }
    SECTION("lying block and size headers") {
        std::string s = readBytes(fixture("appended_raw_zlib_blocks.vti"));  // UInt32 header words
        const std::size_t at = appendedStart(s);
        std::string blocks = s, blockSize = s;
        std::memset(&blocks[at], 0xff, 4);
        writeBytes(dir.file("blocks.vti"), blocks);
        REQUIRE_THROWS_WITH(pv::openVolume(dir.file("blocks.vti"), arrayOpts("velocity")),
                            Contains("claims 4294967295 blocks"));
        blockSize[at + 4] = '\0';
        blockSize[at + 5] = '\0';
        blockSize[at + 6] = '\0';
        blockSize[at + 7] = '\x7f';
        writeBytes(dir.file("blocksize.vti"), blockSize);
        REQUIRE_THROWS_WITH(pv::openVolume(dir.file("blocksize.vti"), arrayOpts("velocity")), Contains("corrupt header"));
        std::string raw = readBytes(fixture("appended_raw.vti"));  // UInt64 size word
        raw[appendedStart(raw) + 6] = '\x01';
        writeBytes(dir.file("size.vti"), raw);
        REQUIRE_THROWS_WITH(pv::openVolume(dir.file("size.vti"), arrayOpts("velocity")),
                            Contains("holds") && Contains("need 720") && Contains("too long"));
        REQUIRE_THROWS_WITH(openPatched("appended_raw.vti", "offset=\"0\"", "offset=\"99999999\""),
                            Contains("past the end of the file"));
    }
}

