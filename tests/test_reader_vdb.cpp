// OpenVDB reader tests: Vec3 grids by name, the active bounding box as the lattice, refused transforms and cuts.
#include <openvdb/openvdb.h>

#include <catch2/catch.hpp>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "converter/field_io.h"
#include "converter/volume_reader.h"
#include "core/error.h"
#include "reader_fixtures.h"

namespace fs = std::filesystem;
using Catch::Contains;
using namespace readertest;

// ---- OpenVDB -----------------------------------------------------------------------------------------

namespace {

openvdb::Vec3f vdbValue(int i, int j, int k) { return openvdb::Vec3f(float(i), float(j) * 0.5f, float(k) - 1.f); }

// Active voxels fill the index box (2..6, -1..2, 5..7) except (3,0,6), which stays background.
void writeVdb(const std::string& path, bool rotated) {
    openvdb::initialize();
    auto v = openvdb::Vec3SGrid::create(openvdb::Vec3f(0.f));
    v->setName("velocity");
    openvdb::math::MapBase::Ptr map(
        new openvdb::math::ScaleTranslateMap(openvdb::Vec3d(0.5, 0.25, 2), openvdb::Vec3d(1, 2, 3)));
    v->setTransform(openvdb::math::Transform::Ptr(new openvdb::math::Transform(map)));
    if (rotated) v->transform().postRotate(0.3, openvdb::math::Z_AXIS);
    auto acc = v->getAccessor();
    for (int k = 5; k <= 7; ++k)
        for (int j = -1; j <= 2; ++j)
            for (int i = 2; i <= 6; ++i)
                if (!(i == 3 && j == 0 && k == 6)) acc.setValue(openvdb::Coord(i, j, k), vdbValue(i, j, k));
    auto w = openvdb::Vec3DGrid::create(openvdb::Vec3d(0.0));
    w->setName("other");
    w->getAccessor().setValue(openvdb::Coord(0, 0, 0), openvdb::Vec3d(1, 2, 3));
    w->getAccessor().setValue(openvdb::Coord(1, 1, 1), openvdb::Vec3d(4, 5, 6));
    auto d = openvdb::FloatGrid::create(0.f);
    d->setName("density");
    openvdb::GridPtrVec grids{v, w, d};
    openvdb::io::File(path).write(grids);
}

}  // namespace

TEST_CASE("OpenVDB Vec3 grids", "[readers]") {
    TempDir dir;
    const std::string path = dir.file("f.vdb");
    writeVdb(path, false);
    pv::ReaderOptions o;
    o.grid = "velocity";
    auto r = pv::openVolume(path, o);
    REQUIRE_THAT(r->description(), Contains("velocity"));
    const pv::Grid g = pv::readVolume(*r);
    REQUIRE(g.dims() == pv::Dims{5, 4, 3});
    REQUIRE(g.lattice.spacing == pv::Vec3d{0.5, 0.25, 2});
    REQUIRE(g.lattice.origin == pv::Vec3d{1 + 2 * 0.5, 2 - 0.25, 3 + 5 * 2});
    int wrong = 0;
    for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 5; ++i) {
                const bool hole = i + 2 == 3 && j - 1 == 0 && k + 5 == 6;
                const openvdb::Vec3f e = hole ? openvdb::Vec3f(0.f) : vdbValue(i + 2, j - 1, k + 5);
                for (int a = 0; a < 3; ++a) wrong += g.at(i, j, k)[a] != e[a];
            }
    REQUIRE(wrong == 0);
    requireSlicesMatchWhole(path, o);

    o.grid = "other";  // a Vec3d grid: narrowed to float
    const pv::Grid w = pv::readVolume(*pv::openVolume(path, o));
    REQUIRE(w.dims() == pv::Dims{2, 2, 2});
    REQUIRE(w.at(1, 1, 1)[2] == 6.f);
    REQUIRE(w.at(1, 0, 0)[0] == 0.f);

    SECTION("grid choice errors list the grids") {
        REQUIRE_THROWS_WITH(pv::openVolume(path, pv::ReaderOptions{}),
                            Contains("several Vec3 grids") && Contains("'velocity'") && Contains("'other'") &&
                                Contains("--grid"));
        o.grid = "nope";
        REQUIRE_THROWS_WITH(pv::openVolume(path, o), Contains("no Vec3 grid 'nope'") && Contains("density (float)"));
        o.grid = "density";
        REQUIRE_THROWS_WITH(pv::openVolume(path, o), Contains("no Vec3 grid 'density'"));
    }
    SECTION("rotated transforms, truncated files and non-VDB files are refused") {
        writeVdb(dir.file("rot.vdb"), true);
        o.grid = "velocity";
        REQUIRE_THROWS_WITH(pv::openVolume(dir.file("rot.vdb"), o), Contains("rotated"));
        // A cut either fails cleanly or (when it only removes grids after "velocity") reads the same values.
        const std::string bytes = readBytes(path);
        int refused = 0;
        for (std::size_t cut = 8; cut < bytes.size(); cut += bytes.size() / 40) {
            INFO(cut);
            writeBytes(dir.file("cut.vdb"), bytes.substr(0, cut));
            pv::Grid got;
            try {
                got = pv::readVolume(*pv::openVolume(dir.file("cut.vdb"), o));
            } catch (const pv::Error&) {
                ++refused;
                continue;
            }
            REQUIRE(got.data == g.data);
        }
        REQUIRE(refused > 10);
        // A version word beyond this OpenVDB's (the fuzzer's finding: OpenVDB warned on stderr and read on).
        std::string newer = bytes;
        const std::uint32_t format = 65760;
        std::memcpy(&newer[8], &format, 4);
        writeBytes(dir.file("newer.vdb"), newer);
        REQUIRE_THROWS_WITH(pv::openVolume(dir.file("newer.vdb"), o), Contains("OpenVDB file format 65760, newer than"));
        writeBytes(dir.file("fake.vdb"), "not a vdb at all");
        REQUIRE_THROWS_WITH(pv::openVolume(dir.file("fake.vdb"), o), Contains("not an OpenVDB file"));
    }
}

TEST_CASE("a .vdb whose blosc size word went wild is refused in one line", "[readers]") {
#if defined(__SANITIZE_ADDRESS__)
    // ASan's throwing operator new reports an allocation this large as fatal instead of throwing bad_alloc
    // (allocator_may_return_null covers malloc and nothrow new only), so only the normal build can check it.
    std::cout << "SKIP: under ASan OpenVDB's 72 PB allocation aborts instead of throwing std::bad_alloc" << std::endl;
    std::exit(77);
#endif
    TempDir dir;
    const std::string path = dir.file("f.vdb");
    writeVdb(path, false);
    pv::ReaderOptions o;
    o.grid = "velocity";
    const std::string bytes = readBytes(path);
    // The fuzzer's finding: a blosc chunk's size word gone wild made OpenVDB allocate from it (std::bad_alloc,
    // an abort under ASan). The chunk is found by its layout: an int64 size, then blosc's header (version 2)
    // repeating the size as cbytes at byte 12.
    std::size_t chunk = 0;
    for (std::size_t p = 8; p + 24 < bytes.size() && chunk == 0; ++p) {
        std::int64_t n = 0;
        std::uint32_t cbytes = 0;
        std::memcpy(&n, &bytes[p], 8);
        std::memcpy(&cbytes, &bytes[p + 20], 4);
        if (n > 16 && n < std::int64_t(bytes.size()) && bytes[p + 8] == 2 && cbytes == std::uint64_t(n)) chunk = p;
    }
    REQUIRE(chunk > 0);
    std::string wild = bytes;
    const std::uint64_t huge = 0x00ffffff00ffffffull;
    std::memcpy(&wild[chunk], &huge, 8);
    writeBytes(dir.file("wild.vdb"), wild);
    REQUIRE_THROWS_WITH(pv::openVolume(dir.file("wild.vdb"), o),
                        Contains("wild.vdb") && Contains("OpenVDB could not allocate what the file claims"));
}
