// Tests of the .pvb container: exact round trips, sparse renders and lines equal to dense ones, corruption.
#include <catch2/catch.hpp>

#include <nanovdb/util/IO.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "converter/convert.h"
#include "converter/generator_reader.h"
#include "converter/volume_reader.h"
#include "core/dense_source.h"
#include "core/error.h"
#include "core/extract.h"
#include "core/generators.h"
#include "core/mask.h"
#include "container/pvb_file.h"
#include "container/sparse_source.h"
#include "converter/topology.h"
#include "render/cpu_renderer.h"
#include "render/render_options.h"

namespace fs = std::filesystem;

namespace {

struct TempDir {
    fs::path dir = fs::temp_directory_path() / ("pvcast-pvb-" + std::to_string(::getpid()));
    TempDir() { fs::create_directories(dir); }
    ~TempDir() { fs::remove_all(dir); }
    std::string operator/(const std::string& n) const { return (dir / n).string(); }
};

std::string convert(const TempDir& t, const std::string& name, pv::Dims dims, const char* w = "a") {
    std::string out = t / (name + "-" + w + ".pvb");
    pv::ConvertOptions o;
    o.w = pv::WChoice::parse(w);
    pv::convertToPvb([&] { return pv::openGenerator(name, dims, 0.0); }, out, o);
    return out;
}

pv::Image renderImage(const pvk::FieldSource& src, const pvk::pv_grid& g, const pvk::pv_render_params& p) {
    return pv::renderCpu(src, g, p);
}

// Values of v, w and vorticity in the container's bricks that differ from the dense fields, over every brick node
// inside the lattice.
std::size_t brickMismatches(const pv::PvbFile& file, const pv::FieldSet& dense) {
    const pv::Dims& dims = dense.v.dims();
    const auto* leaves = file.mask().tree().getFirstLeaf();
    std::size_t mismatches = 0;
    for (std::size_t n = 0; n < file.leafCount(); ++n) {
        pv::Brick b;
        file.readBrick(n, b);
        auto o = leaves[n].origin();
        for (int k = 0; k < pv::kBrickDim; ++k)
            for (int j = 0; j < pv::kBrickDim; ++j)
                for (int i = 0; i < pv::kBrickDim; ++i) {
                    int x = o[0] + i, y = o[1] + j, z = o[2] + k;
                    if (x >= dims[0] || y >= dims[1] || z >= dims[2]) continue;
                    int q = pv::Brick::node(i, j, k);
                    for (int a = 0; a < 3; ++a) {
                        mismatches += b.channel(PV_CHANNEL_V + a)[q] != dense.v.at(x, y, z)[a];
                        mismatches += b.channel(PV_CHANNEL_W + a)[q] != dense.w.at(x, y, z)[a];
                    }
                    mismatches += b.channel(PV_CHANNEL_CONTEXT)[q] != dense.context.at(x, y, z)[0];
                }
    }
    return mismatches;
}

// Pixels of each line class in an image: [none, coreline, bifurcation line].
std::array<std::size_t, 3> classPixels(const pv::Image& img) {
    std::array<std::size_t, 3> n{0, 0, 0};
    for (auto c : img.cls) ++n[c];
    return n;
}

// Distance from x to the segment [a, b], all in voxel units.
double segmentDistance(const pv::Vec3d& x, const pv::Vec3d& a, const pv::Vec3d& b) {
    double ab[3], ax[3], ab2 = 0, t = 0;
    for (int k = 0; k < 3; ++k) {
        ab[k] = b[k] - a[k];
        ax[k] = x[k] - a[k];
        ab2 += ab[k] * ab[k];
        t += ab[k] * ax[k];
    }
    t = ab2 > 0 ? std::clamp(t / ab2, 0.0, 1.0) : 0.0;
    double d2 = 0;
    for (int k = 0; k < 3; ++k) d2 += (ax[k] - t * ab[k]) * (ax[k] - t * ab[k]);
    return std::sqrt(d2);
}

// How far the points of `a` lie from the polylines of `b`: the largest distance in voxels from a point of `a` to the
// nearest segment of any line of `b`, and how many points of `a` have a nearest point of `b` of another class.
struct LineDistance {
    double maxVoxels = 0;
    std::size_t points = 0, classMismatches = 0;
};
LineDistance lineDistance(const pv::ExtractResult& a, const pv::ExtractResult& b, const pv::Lattice& L) {
    auto voxels = [&](const pv::Vec3d& x) {
        return pv::Vec3d{x[0] / L.spacing[0], x[1] / L.spacing[1], x[2] / L.spacing[2]};
    };
    LineDistance r;
    for (const auto& la : a.lines)
        for (std::size_t i = 0; i < la.points.size(); ++i) {
            const pv::Vec3d x = voxels(la.points[i]);
            double best = 1e300;
            int bestCls = -1;
            for (const auto& lb : b.lines) {
                const std::size_t n = lb.points.size(), segments = lb.closed ? n : n - 1;
                for (std::size_t k = 0; k < std::max<std::size_t>(segments, 1); ++k) {
                    const std::size_t k1 = n > 1 ? (k + 1) % n : k;
                    const pv::Vec3d p0 = voxels(lb.points[k]), p1 = voxels(lb.points[k1]);
                    const double d = segmentDistance(x, p0, p1);
                    if (d < best) {
                        best = d;
                        // The class of the segment's nearer end: a line may change class between two points.
                        bestCls = segmentDistance(x, p0, p0) <= segmentDistance(x, p1, p1) ? lb.cls[k] : lb.cls[k1];
                    }
                }
            }
            r.maxVoxels = std::max(r.maxVoxels, best);
            r.classMismatches += bestCls != la.cls[i];
            ++r.points;
        }
    return r;
}

}  // namespace

TEST_CASE("every brick value equals the dense field, and sparse renders equal dense ones", "[container]") {
    TempDir t;
    struct Case {
        const char* name;
        pv::Dims dims;
        const char* w;
        bool bifurcations;  // whether the field has bifurcation lines (the moving centre has one coreline only)
    };
    for (Case c : {Case{"stuart", {64, 48, 40}, "a", true}, Case{"moving-center", {40, 40, 40}, "b", false},
                   Case{"tornado", {48, 48, 48}, "a", true}, Case{"abc", {40, 40, 40}, "a", true},
                   // A last leaf row of one cell plane: the one-sided stencils there reach 4 planes back.
                   Case{"moving-center", {33, 21, 42}, "b", false}, Case{"stuart", {37, 26, 34}, "a", true}}) {
        INFO(c.name << " w = " << c.w);
        std::string path = convert(t, c.name, c.dims, c.w);
        pv::FieldSet dense = pv::deriveFields(pv::generate(c.name, c.dims), pv::WChoice::parse(c.w));
        pv::PvbFile file(path);
        CHECK(file.info().fScale == dense.fScale);
        CHECK(file.info().contextMax == Approx(dense.contextMax).epsilon(0));
        pv::SparseSource src(file);
        // Round trip: every node of every brick inside the lattice.
        CHECK(brickMismatches(file, dense) == 0);
        // The container's mask is the dense mask.
        pv::RenderOptions o;
        o.width = 160;
        o.height = 120;
        o.radius = file.info().radius;
        pv::PvMask mask = pv::computeMask(dense, o.radius);
        std::size_t maskDiff = 0;
        for (int k = 0; k < mask.cells[2]; ++k)
            for (int j = 0; j < mask.cells[1]; ++j)
                for (int i = 0; i < mask.cells[0]; ++i) maskDiff += mask.at(i, j, k) != (src.mask(pvk::ivec3(i, j, k)) != 0);
        CHECK(maskDiff == 0);
        pv::DenseSource dsrc(dense, &mask);
        for (bool spheres : {false, true})
            for (int skip : {pvk::PV_SKIP_MASK, pvk::PV_SKIP_HDDA}) {
                o.spheres = spheres;
                o.skip = skip;
                pvk::pv_render_params p = pv::makeRenderParams(o, dense);
                pv::Image a = renderImage(dsrc, dsrc.grid(), p), b = renderImage(src, src.grid(), p);
                // Two empty frames would be equal too: the dense one must show the data set's lines first.
                const auto n = classPixels(a);
                INFO("spheres " << spheres << " skip " << skip << ": " << n[1] << " coreline, " << n[2]
                                << " bifurcation pixels");
                CHECK(n[1] >= a.cls.size() / 200);
                if (c.bifurcations) CHECK(n[2] >= a.cls.size() / 400);
                else CHECK(n[2] == 0);
                CHECK(a.rgba == b.rgba);
                CHECK(a.cls == b.cls);
            }
        // Lines extracted from the container equal the dense ones.
        pv::FieldSet back = pv::denseFields(src);
        pv::FaceFlags faces = pv::computeFaceFlags(back);
        pv::restrictToActive(faces, src);
        pv::ExtractResult ld = pv::extractLines(dense, pv::computeFaceFlags(dense)), ls = pv::extractLines(back, faces);
        REQUIRE(!ld.lines.empty());
        CHECK(ld.lines.size() == ls.lines.size());
        // Point by point, both ways: every point lies on the other extraction's polylines, with its class.
        const pv::Lattice& L = dense.v.lattice;
        const LineDistance ds = lineDistance(ld, ls, L), sd = lineDistance(ls, ld, L);
        INFO("dense -> sparse " << ds.maxVoxels << " voxels, sparse -> dense " << sd.maxVoxels << " voxels");
        CHECK(ds.points == sd.points);
        CHECK(ds.maxVoxels <= 1e-6);
        CHECK(sd.maxVoxels <= 1e-6);
        CHECK(ds.classMismatches == 0);
        CHECK(sd.classMismatches == 0);
    }
}

TEST_CASE("standard NanoVDB export opens with nanovdb::io::readGrid", "[container]") {
    TempDir t;
    std::string path = convert(t, "stuart", {40, 40, 40});
    pv::PvbFile file(path);
    std::string nvdb = t / "stuart.nvdb";
    // The bricks hold normalised fields; the export gives the input's values back, exactly (powers of two).
    pv::exportNanoVdb(
        nvdb, file.maskBytes(), file.info().lattice,
        [&](std::size_t i) {
            pv::Brick b;
            file.readBrick(i, b);
            return b;
        },
        file.info().vUnit, file.info().wUnit);
    auto v = nanovdb::io::readGrid(nvdb, "v");
    auto* gv = v.grid<nanovdb::Vec3f>();
    REQUIRE(gv != nullptr);
    auto m = nanovdb::io::readGrid(nvdb, "mask");
    auto* gm = m.grid<nanovdb::ValueMask>();
    REQUIRE(gm != nullptr);
    CHECK(gm->activeVoxelCount() == file.mask().activeVoxelCount());
    CHECK(nanovdb::io::readGrid(nvdb, "w").grid<nanovdb::Vec3f>() != nullptr);
    CHECK(nanovdb::io::readGrid(nvdb, "vorticity").grid<float>() != nullptr);
    CHECK(nanovdb::io::readGrid(nvdb, "swirl").grid<float>() != nullptr);
    // Values sit at each voxel's lowest node: compare one active voxel against the analytic field.
    pv::Grid dense = pv::generate("stuart", {40, 40, 40});
    auto acc = gv->getAccessor();
    const auto* leaf = gm->tree().getFirstLeaf();
    nanovdb::Coord c = leaf->origin();
    for (auto it = leaf->valueMask().beginOn(); it; ++it) {
        c = leaf->offsetToGlobalCoord(*it);
        break;
    }
    nanovdb::Vec3f val = acc.getValue(c);
    for (int a = 0; a < 3; ++a) CHECK(val[a] == dense.at(c[0], c[1], c[2])[a]);
}

TEST_CASE("corrupt and truncated containers are refused on load", "[container]") {
    TempDir t;
    std::string path = convert(t, "moving-center", {24, 24, 24});
    std::string bytes;
    {
        std::ifstream f(path, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(f), {});
    }
    auto writeVariant = [&](const std::string& name, const std::string& b) {
        std::ofstream f(t / name, std::ios::binary);
        f.write(b.data(), std::streamsize(b.size()));
        return t / name;
    };
    SECTION("truncated") {
        CHECK_THROWS_WITH(pv::PvbFile(writeVariant("cut.pvb", bytes.substr(0, bytes.size() / 2))),
                          Catch::Contains("truncated"));
        CHECK_THROWS_WITH(pv::PvbFile(writeVariant("tiny.pvb", bytes.substr(0, 50))), Catch::Contains("too short"));
    }
    SECTION("bad magic") {
        std::string b = bytes;
        b[0] = 'X';
        CHECK_THROWS_WITH(pv::PvbFile(writeVariant("magic.pvb", b)), Catch::Contains("not a .pvb"));
    }
    SECTION("header bit flip") {
        std::string b = bytes;
        b[40] ^= 1;
        CHECK_THROWS_WITH(pv::PvbFile(writeVariant("hdr.pvb", b)), Catch::Contains("header checksum"));
    }
    SECTION("brick bit flip is caught when the brick is read") {
        pv::PvbFile good(path);
        std::string b = bytes;
        b[good.entry(0).offset + good.entry(0).size / 2] ^= 0x10;
        pv::PvbFile bad(writeVariant("brick.pvb", b));
        pv::Brick out;
        CHECK_THROWS_WITH(bad.readBrick(0, out), Catch::Contains("checksum mismatch in brick 0"));
    }
    SECTION("mask bit flip") {
        pv::PvbFile good(path);
        std::string b = bytes;
        b[good.header().maskOffset + 100] ^= 0x4;
        CHECK_THROWS_WITH(pv::PvbFile(writeVariant("mask.pvb", b)), Catch::Contains("mask grid checksum"));
    }
}

TEST_CASE("a failed conversion leaves no output behind", "[container]") {
    TempDir t;
    pv::ConvertOptions o;
    CHECK_THROWS_WITH(pv::convertToPvb([] { return pv::openGenerator("stuart", {16, 16, 16}, 0.0); },
                                       t / "missing/dir/x.pvb", o),
                      Catch::Contains("cannot write '" + t / "missing/dir/x.pvb" + "'"));
    CHECK_FALSE(fs::exists(t / "missing"));
    for (const auto& e : fs::directory_iterator(t.dir)) CHECK(e.path().string().find(".tmp") == std::string::npos);
}

TEST_CASE("with w from a file, bricks hold that w, v and the vorticity exactly", "[container]") {
    TempDir t;
    const pv::Dims dims{30, 27, 35};
    pv::Grid v = pv::generate("stuart", dims);
    // Any field on v's lattice serves as w; b of the same v makes the expected values easy to get.
    pv::FieldSet dense = pv::deriveFields(v, pv::WChoice::parse("b"));
    std::string wPath = t / "w.raw";
    {
        std::ofstream f(wPath, std::ios::binary);
        f.write(reinterpret_cast<const char*>(dense.w.data.data()), std::streamsize(dense.w.data.size() * sizeof(float)));
    }
    pv::ReaderOptions ro;
    ro.dims = dims;
    ro.haveDims = true;
    ro.origin = v.lattice.origin;
    ro.spacing = v.lattice.spacing;
    pv::ConvertOptions o;
    o.w = pv::WChoice::parse(wPath);
    o.openW = [&] { return pv::openVolume(wPath, ro); };
    std::string out = t / "file-w.pvb";
    pv::convertToPvb([&] { return pv::openGenerator("stuart", dims, 0.0); }, out, o);
    pv::PvbFile file(out);
    CHECK(file.info().wKind == 2);
    // The converter normalises that w by its own unit, as the dense path does with the same file.
    const pv::FieldSet expected = pv::deriveFields(v, pv::WChoice::parse(wPath), &dense.w);
    CHECK(file.info().fScale == expected.fScale);
    CHECK(file.info().wUnit == expected.wUnit);
    CHECK(file.leafCount() > 0);
    CHECK(brickMismatches(file, expected) == 0);
}

// The march's topology queries (shaders/pv_topology.h) are a hand-written descent, so they are checked against
// PNanoVDB's own read accessor and NanoVDB's C++ tree, cell by cell over a box.
namespace {

struct DescentCheck {
    std::size_t cells = 0, wrong = 0, bitWrong = 0;
    std::map<int, std::size_t> dims;  // how many cells ended at each node size
};

DescentCheck checkDescent(const nanovdb::NanoGrid<nanovdb::ValueMask>& grid, std::size_t bytes, pvk::ivec3 lo,
                          pvk::ivec3 hi) {
    pnanovdb_buf_t buf = pnanovdb_make_buf(const_cast<std::uint32_t*>(reinterpret_cast<const std::uint32_t*>(&grid)), bytes / 4);
    const auto* firstLeaf = grid.tree().getFirstLeaf();
    auto acc = grid.getAccessor();
    DescentCheck r;
    for (int k = lo.z; k < hi.z; ++k)
        for (int j = lo.y; j < hi.y; ++j)
            for (int i = lo.x; i < hi.x; ++i) {
                pvk::ivec3 c(i, j, k);
                int leaf, node, on;
                int dim = pvk::pv_topo_find(buf, c, leaf, node, on);
                pnanovdb_grid_handle_t gh{pnanovdb_address_null()};
                pnanovdb_readaccessor_t ra;
                pnanovdb_readaccessor_init(&ra, pnanovdb_tree_get_root(buf, pnanovdb_grid_get_tree(buf, gh)));
                pnanovdb_coord_t ijk{i, j, k};
                int refDim = int(pnanovdb_readaccessor_get_dim(PNANOVDB_GRID_TYPE_MASK, buf, &ra, &ijk));
                int refOn = pnanovdb_readaccessor_is_active(PNANOVDB_GRID_TYPE_MASK, buf, &ra, &ijk) ? 1 : 0;
                const auto* refLeaf = acc.probeLeaf(nanovdb::Coord(i, j, k));
                int refIndex = refLeaf ? int(refLeaf - firstLeaf) : -1;
                ++r.cells;
                ++r.dims[dim];
                r.wrong += dim != refDim || on != refOn || leaf != refIndex;
                if (dim == 1) r.bitWrong += pvk::pv_topo_leaf_bit(buf, node, c) != refOn;
            }
    return r;
}

}  // namespace

TEST_CASE("the one-pass topology descent answers as NanoVDB's accessors do", "[container]") {
    SECTION("a topology with leaves, empty lower and upper nodes and several root tiles") {
        pv::Lattice L;
        L.dims = {9000, 300, 300};
        pv::TopologyBuilder b(L);
        const int cells[][3] = {{0, 0, 0}, {7, 7, 7}, {9, 3, 1}, {130, 2, 2}, {131, 2, 2}, {5000, 20, 20}, {8, 260, 17}};
        for (const auto& c : cells) b.activate(c[0], c[1], c[2]);
        b.touchLeaf(300, 140, 0);  // a leaf with no active cell
        std::vector<std::uint8_t> bytes = b.finish();
        const auto* grid = reinterpret_cast<const nanovdb::NanoGrid<nanovdb::ValueMask>*>(bytes.data());
        // Boxes around each cell, one beyond the first root tile and one in negative space.
        std::map<int, std::size_t> dims;
        std::size_t wrong = 0, bitWrong = 0;
        for (pvk::ivec3 at : {pvk::ivec3(-12, -12, -12), pvk::ivec3(120, -4, -4), pvk::ivec3(4090, 10, 10),
                              pvk::ivec3(4990, 10, 10), pvk::ivec3(290, 130, -6), pvk::ivec3(0, 250, 10)}) {
            DescentCheck r = checkDescent(*grid, bytes.size(), at, at + pvk::ivec3(24, 24, 24));
            wrong += r.wrong;
            bitWrong += r.bitWrong;
            for (auto& kv : r.dims) dims[kv.first] += kv.second;
        }
        CHECK(wrong == 0);
        CHECK(bitWrong == 0);
        // Every level answered somewhere: leaves, empty leaf slots (8), lower nodes (128), root tiles (4096).
        CHECK(dims.size() == 4);
        CHECK(dims[1] > 0);
        CHECK(dims[8] > 0);
        CHECK(dims[128] > 0);
        CHECK(dims[4096] > 0);
    }
    SECTION("converted containers") {
        TempDir t;
        for (const char* name : {"borromean", "tornado"}) {
            INFO(name);
            pv::PvbFile file(convert(t, name, {40, 36, 48}));
            DescentCheck r = checkDescent(file.mask(), file.header().maskSize, pvk::ivec3(-9), pvk::ivec3(49, 45, 57));
            CHECK(r.cells == std::size_t(58 * 54 * 66));
            CHECK(r.dims[1] > 0);
            CHECK(r.dims[1] < r.cells);
            CHECK(r.wrong == 0);
            CHECK(r.bitWrong == 0);
        }
    }
}
