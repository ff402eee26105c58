// Legacy VTK and the shared VTK fixtures: every fixture reads to its analytic field; legacy parse errors.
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

// ---- VTK fixtures ---------------------------------------------------------------------------------

TEST_CASE("every VTK fixture reads to the analytic fields", "[readers]") {
    for (const char* name : kVtkFixtures) {
        INFO(name);
        const std::string path = fixture(name);
        for (bool other : {false, true}) {
            const pv::ReaderOptions o = arrayOpts(other ? "other" : "velocity");
            auto r = pv::openVolume(path, o);
            REQUIRE_THAT(r->description(), Contains(other ? "'other'" : "'velocity'"));
            requireFixtureField(pv::readVolume(*r), other);
            requireSlicesMatchWhole(path, o);
        }
        // Two vector arrays: no silent default, and the message names both.
        REQUIRE_THROWS_WITH(pv::openVolume(path, pv::ReaderOptions{}),
                            Contains("several vector point arrays") && Contains("'velocity'") && Contains("'other'") &&
                                Contains("--array"));
        REQUIRE_THROWS_WITH(pv::openVolume(path, arrayOpts("pressure")),
                            Contains("no point array 'pressure'") && Contains("velocity") && Contains("other"));
    }
}

TEST_CASE("readField reads VTK inputs through openVolume", "[readers]") {
    // A file with a single vector array needs no --array: the legacy ASCII fixture without its FIELD block.
    TempDir dir;
    std::string s = readBytes(fixture("legacy_ascii.vtk"));
    const std::size_t field = s.find("FIELD FieldData 1");
    REQUIRE(field != std::string::npos);
    writeBytes(dir.file("one.vtk"), s.substr(0, field));
    pv::RawOptions none;
    requireFixtureField(pv::readField(dir.file("one.vtk"), none), false);
}

TEST_CASE("legacy VTK errors", "[readers]") {
    TempDir dir;
    const std::string head = "# vtk DataFile Version 3.0\ntitle\nASCII\n";
    auto open = [&](const std::string& text) {
        writeBytes(dir.file("e.vtk"), text);
        return pv::readVolume(*pv::openVolume(dir.file("e.vtk"), pv::ReaderOptions{}));
    };
    const std::string values = [] {
        std::string v;
        for (int i = 0; i < 8 * 3; ++i) v += std::to_string(i) + " ";
        return v;
    }();
    REQUIRE(open(head + "DATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\nASPECT_RATIO 1 2 3\nPOINT_DATA 8\n"
                        "VECTORS v double\n" + values + "\n")
                .lattice.spacing == pv::Vec3d{1, 2, 3});
    REQUIRE_THROWS_WITH(open(head + "DATASET RECTILINEAR_GRID\nDIMENSIONS 2 2 2\n"),
                        Contains("unsupported VTK dataset 'RECTILINEAR_GRID'"));
    REQUIRE_THROWS_WITH(open("# not vtk\n"), Contains("not a legacy VTK file"));
    REQUIRE_THROWS_WITH(open("# vtk DataFile Version 3.0\ntitle\nHEX\n"), Contains("ASCII or BINARY"));
    REQUIRE_THROWS_WITH(open(head + "DATASET STRUCTURED_POINTS\nDIMENSIONS 2 0 2\n"), Contains("must be positive"));
    REQUIRE_THROWS_WITH(open(head + "DATASET STRUCTURED_POINTS\nDIMENSIONS 2 -3 2\n"), Contains("must be positive"));
    REQUIRE_THROWS_WITH(open(head + "DATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\nSPACING 1 0 1\nPOINT_DATA 8\n"
                                    "VECTORS v float\n" + values),
                        Contains("spacing along axis 1 is 0"));
    REQUIRE_THROWS_WITH(open(head + "DATASET STRUCTURED_POINTS\nDIMENSIONS 50000 50000 50000\nPOINT_DATA 8\n"),
                        Contains("does not match DIMENSIONS"));
    REQUIRE_THROWS_WITH(open(head + "DATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\nPOINT_DATA 8\nVECTORS v float\n1 2 3\n"),
                        Contains("truncated"));
    REQUIRE_THROWS_WITH(open(head + "DATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\nPOINT_DATA 8\nVECTORS v float\n" +
                             values.substr(0, values.size() - 4) + " abc\n"),
                        Contains("'abc' is not a number"));
    REQUIRE_THROWS_WITH(open(head + "DATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\nPOINT_DATA 8\nWIBBLE v float\n"),
                        Contains("unsupported VTK keyword 'WIBBLE'"));
    REQUIRE_THROWS_WITH(open(head + "DATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\nPOINT_DATA 8\n"
                                    "SCALARS s float 1\nLOOKUP_TABLE default\n1 2 3 4 5 6 7 8\n"),
                        Contains("no 3-component") && Contains("'s (1 x float)'"));
    REQUIRE_THROWS_WITH(open(head + "DATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\nPOINT_DATA 8\n"
                                    "VECTORS v int\n" + values),
                        Contains("no 3-component"));
    SECTION("truncated binary") {
        const std::string s = readBytes(fixture("legacy_binary.vtk"));
        writeBytes(dir.file("cut.vtk"), s.substr(0, s.find("VECTORS") + 100));
        REQUIRE_THROWS_WITH(pv::openVolume(dir.file("cut.vtk"), arrayOpts("velocity")), Contains("truncated"));
    }
}

