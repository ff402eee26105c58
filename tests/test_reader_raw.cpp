// Raw reader tests: both sample types and byte orders, exact size checks, hostile dims; format sniffing.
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

// ---- raw ---------------------------------------------------------------------------------------

TEST_CASE("raw float32 and float64, little and big endian", "[readers]") {
    TempDir dir;
    const pv::Dims dims{4, 3, 5};
    const std::vector<double> v = sampleValues(4 * 3 * 5 * 3);
    for (bool big : {false, true})
        for (bool f64 : {false, true}) {
            const std::string path = dir.file(std::string("f") + (f64 ? "64" : "32") + (big ? "be" : "le") + ".raw");
            writeBytes(path, f64 ? bytesOf(v, big) : bytesOf(std::vector<float>(v.begin(), v.end()), big));
            pv::ReaderOptions o = rawOpts(dims);
            o.rawType = f64 ? pv::ReaderOptions::Type::Float64 : pv::ReaderOptions::Type::Float32;
            o.bigEndian = big;
            o.origin = {1, 2, 3};
            o.spacing = {0.5, 2, 4};
            auto r = pv::openVolume(path, o);
            REQUIRE_THAT(r->description(), Contains(f64 ? "float64" : "float32") &&
                                               Contains(big ? "big-endian" : "little-endian"));
            const pv::Grid g = pv::readVolume(*r);
            REQUIRE(g.lattice.dims == dims);
            REQUIRE(g.lattice.origin == pv::Vec3d{1, 2, 3});
            REQUIRE(g.lattice.spacing == pv::Vec3d{0.5, 2, 4});
            REQUIRE(g.data == std::vector<float>(v.begin(), v.end()));
            requireSlicesMatchWhole(path, o);
        }
}

TEST_CASE("raw reader errors", "[readers]") {
    TempDir dir;
    const std::string path = dir.file("x.raw");
    writeBytes(path, std::string(1000, '\0'));
    REQUIRE_THROWS_WITH(pv::openVolume(path, rawOpts({16, 16, 16})),
                        Contains("'" + path + "' has 1000 bytes but dims 16 16 16") && Contains("need 49152") &&
                            Contains("(truncated)"));
    REQUIRE_THROWS_WITH(pv::openVolume(path, rawOpts({4, 4, 4})), Contains("768") && Contains("too long"));
    pv::ReaderOptions f64 = rawOpts({5, 5, 6}, 1);
    f64.rawType = pv::ReaderOptions::Type::Float64;
    REQUIRE_THROWS_WITH(pv::openVolume(path, f64), Contains("float64") && Contains("1000 bytes") && Contains("truncated"));
    REQUIRE_THROWS_WITH(pv::openVolume(path, pv::ReaderOptions{}), Contains("needs --dims NX NY NZ"));
    REQUIRE_THROWS_WITH(pv::openVolume(dir.file("gone.raw"), rawOpts({4, 4, 4})),
                        Contains("cannot open") && Contains("gone.raw"));
    REQUIRE_THROWS_WITH(pv::openVolume(dir.path.string() + "/", rawOpts({4, 4, 4})), Contains("cannot open"));
    SECTION("hostile dims and geometry") {
        REQUIRE_THROWS_WITH(pv::openVolume(path, rawOpts({-4, 4, 4})), Contains("dims must be at least 2"));
        REQUIRE_THROWS_WITH(pv::openVolume(path, rawOpts({0, 0, 0})), Contains("dims must be at least 2"));
        // 1e15 nodes: refused from the header alone, long before anything is allocated.
        REQUIRE_THROWS_WITH(pv::openVolume(path, rawOpts({100000, 100000, 100000})),
                            Contains("GiB") && Contains("refusing"));
        REQUIRE_THROWS_WITH(pv::openVolume(path, rawOpts({4, 4, 4}, 0)), Contains("components"));
        pv::ReaderOptions o = rawOpts({4, 4, 4});
        o.spacing = {1, 0, 1};
        REQUIRE_THROWS_WITH(pv::openVolume(path, o), Contains("spacing along axis 1 is 0"));
        o.spacing = {1, 1, 1};
        o.origin = {0, std::nan(""), 0};
        REQUIRE_THROWS_WITH(pv::openVolume(path, o), Contains("origin is not finite"));
    }
}

TEST_CASE("unknown formats are named, and content sniffing finds headers behind odd extensions", "[readers]") {
    TempDir dir;
    writeBytes(dir.file("mystery.xyz"), "hello");
    REQUIRE_THROWS_WITH(pv::openVolume(dir.file("mystery.xyz"), pv::ReaderOptions{}), Contains("unknown input format"));
    writeBytes(dir.file("renamed.data"), readBytes(fixture("legacy_binary.vtk")));
    requireFixtureField(pv::readVolume(*pv::openVolume(dir.file("renamed.data"), arrayOpts("velocity"))), false);
}

