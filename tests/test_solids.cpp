// Solids and blanked nodes: marked by the readers, left out of the derivatives, the mask, the lines and the image.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>

#include "cli_run.h"
#include "container/brick_codec.h"
#include "container/pvb_file.h"
#include "converter/convert.h"
#include "converter/field_io.h"
#include "converter/fluid_mask.h"
#include "converter/memory_reader.h"
#include "core/error.h"
#include "core/extract.h"
#include "core/generators.h"
#include "core/mask.h"
#include "input/convert_input.h"
#include "input/input.h"
#include "input/scene.h"
#include "render/frame_renderer.h"

using Catch::Contains;

namespace {

const float kNaN = std::numeric_limits<float>::quiet_NaN();

// The moving center (one straight line, x = 3/2 - t/2, y = t/2 - 1/2) with a ball of solid around its middle.
const pv::Vec3d kBall{0.5, 0.5, 2.0};
const double kBallR = 0.6;

double distToBall(const pv::Vec3d& p) { return std::hypot(p[0] - kBall[0], p[1] - kBall[1], p[2] - kBall[2]); }

// v and its fluid mask (1 outside the ball, 0 inside) as NRRD files in s.
void writeBallInputs(const pvtest::Scratch& s, int n) {
    const pv::Grid v = pv::generate("moving-center", {n, n, n});
    pv::Grid mask(v.lattice, 1);
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) mask.at(i, j, k)[0] = distToBall(v.lattice.world(i, j, k)) < kBallR ? 0.f : 1.f;
    pv::writeNrrd(s / "v.nhdr", v);
    pv::writeNrrd(s / "fluid.nhdr", mask);
}

pv::InputOptions ballInput(const pvtest::Scratch& s) {
    pv::InputOptions in;
    in.input = s / "v.nhdr";
    in.maskArray = s / "fluid.nhdr";
    return in;
}

pv::Frame renderOf(pv::Scene scene, const pv::RenderOptions& o) {
    pv::RendererOptions ro;
    ro.backend = "cpu";
    pv::FrameRenderer r(std::move(scene), ro);
    return r.render(o);
}

pv::RenderOptions ballView() {
    pv::RenderOptions o;
    o.width = 96;
    o.height = 96;
    o.camera.position = pv::Vec3d{4.5, -3.5, 2.0};
    o.camera.target = kBall;
    o.camera.fovDeg = 40;
    return o;
}

}  // namespace

TEST_CASE("a linear field's Jacobian is exact beside a solid, where the stencils stay in the fluid", "[solids]") {
    const pv::Lattice L{{12, 9, 10}, {0, 0, 0}, {0.1, 0.2, 0.15}};
    pv::Grid v(L, 3);
    for (int k = 0; k < L.dims[2]; ++k)
        for (int j = 0; j < L.dims[1]; ++j)
            for (int i = 0; i < L.dims[0]; ++i) {
                const pv::Vec3d x = L.world(i, j, k);
                float* p = v.at(i, j, k);
                p[0] = float(x[0] + 2 * x[1]);
                p[1] = float(-3 * x[2]);
                p[2] = float(0.5 * x[0] + x[1] - x[2]);
                // A solid slab and a solid column: nodes beside them see it one and two nodes away.
                if (i == 5 || (j == 4 && k == 6)) p[0] = p[1] = p[2] = kNaN;
            }
    const pv::Grid J = pv::jacobian(v);
    const double want[9] = {1, 2, 0, 0, 0, -3, 0.5, 1, -1};
    std::size_t checked = 0, nan = 0;
    for (int k = 0; k < L.dims[2]; ++k)
        for (int j = 0; j < L.dims[1]; ++j)
            for (int i = 0; i < L.dims[0]; ++i) {
                const float* m = J.at(i, j, k);
                if (!std::isfinite(v.at(i, j, k)[0])) continue;
                bool finite = true;
                for (int e = 0; e < 9; ++e) finite = finite && std::isfinite(m[e]);
                if (!finite) {
                    ++nan;
                    continue;
                }
                for (int e = 0; e < 9; ++e) CHECK(m[e] == Approx(want[e]).margin(1e-4));
                ++checked;
            }
    // Every fluid node has a neighbour pair or a neighbour on each axis here, so every one has its J.
    CHECK(nan == 0);
    CHECK(checked == L.nodeCount() - 9 * 10 - 12 + 1);
}

TEST_CASE("the data's scales leave the solid's nodes out", "[solids]") {
    pv::Grid v = pv::generate("tornado", {24, 24, 24});
    const pv::FieldSet whole = pv::deriveFields(v, pv::WChoice::parse("a"));
    // A solid corner: its nodes are out of every sum and count, and the context is 0 there.
    double sum = 0;
    std::size_t fluid = 0;
    for (int k = 0; k < 24; ++k)
        for (int j = 0; j < 24; ++j)
            for (int i = 0; i < 24; ++i) {
                float* p = v.at(i, j, k);
                if (i < 6 && j < 6 && k < 6) {
                    p[0] = p[1] = p[2] = kNaN;
                    continue;
                }
                sum += double(p[0]) * p[0] + double(p[1]) * p[1] + double(p[2]) * p[2];
                ++fluid;
            }
    const pv::FieldSet fs = pv::deriveFields(v, pv::WChoice::parse("a"));
    CHECK(fs.vScale * fs.vUnit == Approx(std::sqrt(sum / double(fluid))).epsilon(1e-9));  // vScale is normalised
    CHECK(std::isfinite(fs.fScale));
    CHECK(fs.contextHigh > 0);
    CHECK(fs.contextHigh <= fs.contextMax);
    for (int k = 0; k < 6; ++k) CHECK(fs.context.at(k, k, k)[0] == 0.f);
    CHECK(std::isnan(fs.w.at(0, 0, 0)[0]));
    // Far from the solid, nothing changed.
    CHECK(fs.w.at(18, 18, 18)[0] == whole.w.at(18, 18, 18)[0]);
}

TEST_CASE("NaN refuses the input, unless --nan-as-solid makes it a solid's mark", "[solids]") {
    pv::Grid v = pv::generate("moving-center", {16, 16, 16});
    v.at(3, 4, 5)[1] = kNaN;
    v.at(9, 9, 9)[2] = std::numeric_limits<float>::infinity();
    pv::MemoryVolume m{v.data.data(), pv::SampleType::Float32, v.lattice, 3, {16 * 16 * 12, 16 * 12, 12, 4}, "v"};
    pv::Grid out(v.lattice, 3);
    {
        auto r = pv::openMemoryVolume(m);
        const pv::MarkCounts c = pv::readMarked(*r, 0, 16, out.data.data(), pv::NanPolicy::Refuse);
        CHECK(c.nonFinite == 2);
    }
    {
        auto r = pv::openMemoryVolume(m);
        const pv::MarkCounts c = pv::readMarked(*r, 0, 16, out.data.data(), pv::NanPolicy::Solid);
        CHECK(c.nonFinite == 0);
        CHECK(c.solidNodes == 2);
        for (int q = 0; q < 3; ++q) {
            CHECK(std::isnan(out.at(3, 4, 5)[q]));
            CHECK(std::isnan(out.at(9, 9, 9)[q]));
        }
        CHECK(out.at(3, 4, 6)[1] == v.at(3, 4, 6)[1]);
    }
    auto r = pv::openMemoryVolume(m);
    REQUIRE_THROWS_WITH(pv::loadFields(*r, "v", pv::WChoice::parse("a"), nullptr),
                        Contains("2 NaN/Inf values; refusing (--nan-as-solid"));
    auto r2 = pv::openMemoryVolume(m);
    const pv::FieldSet fs = pv::loadFields(*r2, "v", pv::WChoice::parse("a"), nullptr, true);
    CHECK(std::isnan(fs.v.at(3, 4, 5)[0]));
}

TEST_CASE("a mask array's zero nodes, and the nodes around its blanked cells, are no fluid", "[solids]") {
    const pv::Lattice L{{5, 4, 3}, {0, 0, 0}, {1, 1, 1}};
    std::vector<float> v(L.nodeCount() * 3, 1.f), nodeMask(L.nodeCount(), 1.f), cellMask(4 * 3 * 2, 0.f);
    nodeMask[L.index(2, 1, 1)] = 0.f;
    cellMask[(1 * 3 + 2) * 4 + 3] = 32.f;  // cell (3, 2, 1): VTK's HIDDENCELL
    cellMask[0] = 1.f;                     // a duplicate cell (ghost level), still fluid
    auto mem = [&](const std::vector<float>& d, const pv::Lattice& l, int comps) {
        const std::int64_t c = comps * 4;
        return pv::openMemoryVolume(pv::MemoryVolume{d.data(), pv::SampleType::Float32, l, comps,
                                                     {l.dims[0] * l.dims[1] * c, l.dims[0] * c, c, 4}, "m"});
    };
    pv::Lattice cells = L;
    cells.dims = {4, 3, 2};
    auto byNodes = pv::withFluidMask(mem(v, L, 3), mem(nodeMask, L, 1), false, pv::FluidRule::NonZero, "mask");
    auto byCells = pv::withFluidMask(mem(v, L, 3), mem(cellMask, cells, 1), true, pv::FluidRule::GhostCell, "ghosts");
    std::vector<std::uint8_t> a(L.nodeCount()), b(L.nodeCount());
    byNodes->readFluid(0, 3, a.data());
    byCells->readFluid(0, 3, b.data());
    for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 5; ++i) {
                CHECK(a[L.index(i, j, k)] == ((i == 2 && j == 1 && k == 1) ? 0 : 1));
                const bool corner = i >= 3 && j >= 2 && k >= 1;
                CHECK(b[L.index(i, j, k)] == (corner ? 0 : 1));
            }
    // Slices read alone give the same marks.
    std::vector<std::uint8_t> top(20);
    byCells->readFluid(2, 3, top.data());
    for (int q = 0; q < 20; ++q) CHECK(top[std::size_t(q)] == b[std::size_t(40 + q)]);
    REQUIRE_THROWS_WITH(pv::withFluidMask(mem(v, L, 3), mem(nodeMask, cells, 1), false, pv::FluidRule::NonZero, "m"),
                        Contains("mask 'm' has 4x3x2 nodes but the field has 5x4x3"));
}

TEST_CASE("the moving center's line stops at a solid ball's wall in the lines, and the tubes do", "[solids]") {
    pvtest::Scratch s;
    const int n = 32;
    writeBallInputs(s, n);
    const pv::FieldSet fs = pv::loadFields(ballInput(s), false);
    const double h = fs.v.lattice.spacing[0];
    pv::FaceFlags faces = pv::computeFaceFlags(fs);
    pv::keepStrongFaces(faces, fs, pv::strengthRate(pv::kDefaultMinStrength, fs.vScale, fs.v.lattice));
    const pv::ExtractResult r = pv::extractLines(fs, faces);
    double nearest = 1e30, lowT = 1e30, highT = -1e30;
    std::size_t points = 0;
    for (const auto& l : r.lines)
        for (const auto& p : l.points) {
            nearest = std::min(nearest, distToBall(p));
            lowT = std::min(lowT, p[2]);
            highT = std::max(highT, p[2]);
            ++points;
        }
    INFO(r.lines.size() << " lines, " << points << " points; nearest to the ball's centre " << nearest);
    // No point inside the solid (a face between fluid nodes bulges into the ball by its sagitta, < 0.01 h here);
    // the line reaches the wall within the cells that touch it, on both sides.
    CHECK(nearest >= kBallR - 0.01 * h);
    CHECK(nearest <= kBallR + 2 * std::sqrt(3.0) * h);
    CHECK(r.lines.size() == 2);
    CHECK(lowT < 0.1);
    CHECK(highT > 3.9);

    // The image: no tube is hit inside the solid (but for the caps of the lines that end at its wall).
    const pv::RenderOptions o = ballView();
    const pv::Frame dense = renderOf(pv::openScene(ballInput(s), false, false), o);
    const pvk::pv_render_params p = pv::makeRenderParams(o, fs);
    std::size_t tube = 0, inside = 0;
    for (int y = 0; y < o.height; ++y)
        for (int x = 0; x < o.width; ++x) {
            const float t = dense.image.depth[std::size_t(y) * o.width + x];
            if (t < 0) continue;
            ++tube;
            const pvk::vec3 hit = p.cam_pos + pvk::pv_camera_ray(p, x, y) * t;
            inside += distToBall({hit.x, hit.y, hit.z}) < kBallR - 2 * h;
        }
    INFO(tube << " tube pixels");
    CHECK(tube > 50);
    CHECK(inside == 0);
    // The container carries the solid: its render is the dense one's, byte for byte, and so are all skip modes.
    pv::ConvertParams cp;
    cp.nanAsSolid = ballInput(s).nanAsSolid;
    pv::ConvertOptions co = pv::convertOptions(ballInput(s), cp);
    pv::convertToPvb(pv::inputFactory(ballInput(s), false), s / "ball.pvb", co);
    pv::Scene sc;
    sc.container = std::make_shared<const pv::PvbFile>(s / "ball.pvb");
    sc.lattice = sc.container->info().lattice;
    CHECK(renderOf(sc, o).image.rgba == dense.image.rgba);
    for (int skip : {pvk::PV_SKIP_NONE, pvk::PV_SKIP_MASK}) {
        pv::RenderOptions os = o;
        os.skip = skip;
        CHECK(renderOf(pv::openScene(ballInput(s), false, false), os).image.rgba == dense.image.rgba);
        CHECK(renderOf(sc, os).image.rgba == dense.image.rgba);
    }
}

TEST_CASE("the CLI leaves a NaN-marked region out with --nan-as-solid, as a mask array does", "[solids][cli]") {
    pvtest::Scratch s;
    const int n = 24;
    pv::Grid v = pv::generate("moving-center", {n, n, n});
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
                if (distToBall(v.lattice.world(i, j, k)) < kBallR) v.at(i, j, k)[0] = v.at(i, j, k)[1] = v.at(i, j, k)[2] = kNaN;
    pvtest::writeFloats(s / "v.raw", v.data);
    const std::string raw = (s / "v.raw") + " --dims 24 24 24 --spacing " + std::to_string(v.lattice.spacing[0]) + " " +
                            std::to_string(v.lattice.spacing[1]) + " " + std::to_string(v.lattice.spacing[2]) +
                            " --origin -2 -2 0";
    pvtest::requireCleanFailure(pvtest::pvcast(s, "extract " + raw + " -q -o " + (s / "a.vtk")), "--nan-as-solid");
    REQUIRE(pvtest::pvcast(s, "extract " + raw + " --nan-as-solid -q -o " + (s / "a.vtk")).status == 0);
    pvtest::Run c = pvtest::pvcast(s, "convert " + raw + " --nan-as-solid -q -o " + (s / "a.pvb"));
    REQUIRE(c.status == 0);
    REQUIRE(pvtest::pvcast(s, "extract " + (s / "a.pvb") + " -q -o " + (s / "b.vtk")).status == 0);
    CHECK(pvtest::slurp(s / "a.vtk") == pvtest::slurp(s / "b.vtk"));
    pvtest::Run info = pvtest::pvcast(s, "info " + raw + " --nan-as-solid --json");
    CHECK_THAT(info.out, Contains("\"solid_nodes\""));
    pvtest::requireCleanFailure(pvtest::pvcast(s, "convert " + raw + " --nan zero --nan-as-solid -q -o " + (s / "c.pvb")),
                                "contradict");
}

TEST_CASE("bricks keep a solid's NaN marks and refuse any other NaN", "[solids][container]") {
    pv::Brick b;
    for (int c = 0; c < 8; ++c)
        for (int q = 0; q < pv::kBrickNodes; ++q) b.channel(c)[q] = float(c + q % 7);
    for (int c = 0; c < 6; ++c) b.channel(c)[5] = kNaN;  // a node that is no fluid
    for (int c = 3; c < 6; ++c) b.channel(c)[9] = kNaN;  // a fluid node whose w has no derivative
    pv::Brick out;
    const std::string frame = pv::encodeBrick(b);
    pv::decodeBrick(frame.data(), frame.size(), out);
    CHECK(std::isnan(out.channel(0)[5]));
    CHECK(std::isnan(out.channel(4)[9]));
    CHECK(out.channel(0)[9] == b.channel(0)[9]);
    for (auto bad : {std::pair<int, int>{1, 17}, {6, 5}, {0, 9}}) {
        pv::Brick x = b;
        x.channel(bad.first)[bad.second] = kNaN;  // one component alone, a scalar, or v without its w
        const std::string f = pv::encodeBrick(x);
        CHECK_THROWS_WITH(pv::decodeBrick(f.data(), f.size(), out), Contains("holds NaN or Inf"));
    }
}

namespace {

// A 4 x 3 x 2 node .vti in ASCII: velocity 1 everywhere, the arrays `extra` (point or cell data) beside it.
std::string vtiText(const std::string& pointExtra, const std::string& cellExtra) {
    std::string v;
    for (int q = 0; q < 24; ++q) v += "1 0 0 ";
    return "<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
           "<ImageData WholeExtent=\"0 3 0 2 0 1\" Origin=\"0 0 0\" Spacing=\"1 1 1\">\n<Piece Extent=\"0 3 0 2 0 1\">\n"
           "<PointData><DataArray type=\"Float32\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">" +
           v + "</DataArray>" + pointExtra + "</PointData>\n<CellData>" + cellExtra +
           "</CellData>\n</Piece>\n</ImageData>\n</VTKFile>\n";
}

std::vector<std::uint8_t> fluidOf(const std::string& path, const std::string& maskArray = "") {
    pv::ReaderOptions ro;
    ro.maskArray = maskArray;
    auto r = pv::openVolume(path, ro);
    std::vector<std::uint8_t> f(24, 1);
    if (r->hasSolids()) r->readFluid(0, 2, f.data());
    return f;
}

}  // namespace

TEST_CASE("a .vti's vtkGhostType and vtkValidPointMask mark nodes without being asked, --mask-array any array", "[solids]") {
    pvtest::Scratch s;
    auto write = [&](const std::string& name, const std::string& text) {
        std::ofstream(s / name) << text;
        return s / name;
    };
    std::string ghosts = "<DataArray type=\"UInt8\" Name=\"vtkGhostType\" format=\"ascii\">";
    for (int q = 0; q < 24; ++q) ghosts += q == 5 ? "2 " : q == 7 ? "1 " : "0 ";  // hidden point 5, duplicate 7
    ghosts += "</DataArray>";
    std::string valid = "<DataArray type=\"Int8\" Name=\"vtkValidPointMask\" format=\"ascii\">";
    for (int q = 0; q < 24; ++q) valid += q == 11 ? "0 " : "1 ";
    valid += "</DataArray>";
    const std::string cells = "<DataArray type=\"UInt8\" Name=\"vtkGhostType\" format=\"ascii\">0 0 0 0 0 32</DataArray>";
    const std::string solid = "<DataArray type=\"Float64\" Name=\"solid\" format=\"ascii\">0 1 1 1 1 1</DataArray>";
    std::vector<std::uint8_t> want(24, 1);
    want[5] = 0;
    CHECK(fluidOf(write("g.vti", vtiText(ghosts, ""))) == want);
    want.assign(24, 1);
    want[11] = 0;
    CHECK(fluidOf(write("v.vti", vtiText(valid, ""))) == want);
    // Hidden cell (2, 1, 0) of 3 x 2 x 1: its 8 nodes.
    want.assign(24, 1);
    for (int k = 0; k < 2; ++k)
        for (int j = 1; j < 3; ++j)
            for (int i = 2; i < 4; ++i) want[std::size_t((k * 3 + j) * 4 + i)] = 0;
    CHECK(fluidOf(write("c.vti", vtiText("", cells))) == want);
    // --mask-array names a cell array whose zero cell (0, 0, 0) is no fluid, and no blanking is applied unasked.
    const std::string m = write("m.vti", vtiText("", solid));
    CHECK(fluidOf(m) == std::vector<std::uint8_t>(24, 1));
    want.assign(24, 1);
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 2; ++i) want[std::size_t((k * 3 + j) * 4 + i)] = 0;
    CHECK(fluidOf(m, "solid") == want);
    REQUIRE_THROWS_WITH(fluidOf(m, "nothing"), Contains("has no point or cell array 'nothing' for --mask-array"));
}
