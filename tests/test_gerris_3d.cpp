// The Gerris reader on 3D points, and the SPHERE set-up shrunk: tiny real gerris3D runs around a sphere.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "converter/gerris_location.h"
#include "converter/volume_reader.h"
#include "core/error.h"
#include "container/extract_lines.h"
#include "core/fields.h"
#include "core/mask.h"
#include "gerris_util.h"

using Catch::Contains;

namespace {

using pvtest::TempDir;

// One unit box at uniform level 4 (h = 1/16), a sphere of radius 0.2 at the centre (an expression: gerris3D
// compiles it, which needs libgfs-dev), U = 1 from the left, sampled at the level's 16^3 cell centres.
const int kLevel = 4, kN = 1 << kLevel;
const double kH = 1.0 / kN, kR = 0.2;
double node(int i) { return -0.5 + (i + 0.5) * kH; }

std::string runSphere(const TempDir& dir, const std::string& outputs) {
    std::ostringstream pts;
    pts.precision(9);
    for (int k = 0; k < kN; ++k)
        for (int j = 0; j < kN; ++j)
            for (int i = 0; i < kN; ++i) pts << node(i) << " " << node(j) << " " << node(k) << "\n";
    pvtest::writeBytes(dir.file("points.txt"), pts.str());
    std::ostringstream s;
    s << "1 0 GfsSimulation GfsBox GfsGEdge {} {\n"
         "  Time { end = 0.05 }\n"
         "  Refine " << kLevel << "\n"
         "  Solid (x*x + y*y + z*z - " << kR * kR << ")\n"
         "  Init {} { U = 1 }\n"
      << outputs << "}\n"
         "GfsBox { left = Boundary { BcDirichlet U 1 } right = BoundaryOutflow }\n";
    pvtest::writeBytes(dir.file("sim.gfs"), s.str());
    pvtest::runIn(dir, "gerris3D sim.gfs");
    return dir.file("loc.txt");
}

// Points whose whole level-4 cell lies inside the sphere: Gerris removes those cells and skips their points.
std::size_t pointsInsideSolidCells() {
    std::size_t n = 0;
    for (int k = 0; k < kN; ++k)
        for (int j = 0; j < kN; ++j)
            for (int i = 0; i < kN; ++i) {
                double far = 0;
                for (int a : {i, j, k}) {
                    const double lo = node(a) - kH / 2, hi = node(a) + kH / 2;
                    far += std::max(lo * lo, hi * hi);
                }
                n += far < kR * kR;
            }
    return n;
}

// The data set's turning sphere (datasets/sphere), shrunk to seconds: one unit box at uniform level 5
// (h = 1/32), a sphere of diameter 0.25 (8 cells) at (-0.25, 0, 0), Re = 100, its surface turning about the
// stream's axis at omega* = Omega D / 2U = 1, sampled at the level's 32^3 cell centres at t = 0.5.
const int kWakeLevel = 5, kWakeN = 1 << kWakeLevel;
const double kWakeH = 1.0 / kWakeN;

std::string runTurningSphere(const TempDir& dir, double omega) {
    std::ostringstream pts;
    pts.precision(9);
    for (int k = 0; k < kWakeN; ++k)
        for (int j = 0; j < kWakeN; ++j)
            for (int i = 0; i < kWakeN; ++i)
                pts << -0.5 + (i + 0.5) * kWakeH << " " << -0.5 + (j + 0.5) * kWakeH << " " << -0.5 + (k + 0.5) * kWakeH << "\n";
    pvtest::writeBytes(dir.file("points.txt"), pts.str());
    std::ostringstream s;
    s << "1 0 GfsSimulation GfsBox GfsGEdge {} {\n"
         "  Time { end = 0.5 }\n"
         "  Refine " << kWakeLevel << "\n"
         "  Solid ((x + 0.25)*(x + 0.25) + y*y + z*z - 0.015625)\n"
         "  SurfaceBc U Dirichlet 0\n"
         "  SurfaceBc V Dirichlet (" << -omega << "*z)\n"
         "  SurfaceBc W Dirichlet (" << omega << "*y)\n"
         "  Init {} { U = 1 }\n"
         "  SourceDiffusion {} U 0.0025\n  SourceDiffusion {} V 0.0025\n  SourceDiffusion {} W 0.0025\n"
         "  OutputLocation { start = 0.5 } loc.txt points.txt { precision = %.9g }\n"
         "}\n"
         "GfsBox { left = Boundary { BcDirichlet U 1 } right = BoundaryOutflow }\n";
    pvtest::writeBytes(dir.file("sim.gfs"), s.str());
    pvtest::runIn(dir, "gerris3D sim.gfs");
    return dir.file("loc.txt");
}

// The length along x of vortex coreline within `r` of the x axis behind the sphere (x > its rear, -0.125).
double axisCorelineLength(const pv::ExtractResult& r, double radius) {
    double length = 0;
    for (const auto& l : r.lines)
        for (std::size_t i = 0; i + 1 < l.points.size(); ++i) {
            const pv::Vec3d &a = l.points[i], &b = l.points[i + 1];
            const bool near = std::hypot(a[1], a[2]) < radius && std::hypot(b[1], b[2]) < radius;
            if (near && l.cls[i] == 1 && l.cls[i + 1] == 1 && a[0] > -0.125 && b[0] > -0.125) length += std::abs(b[0] - a[0]);
        }
    return length;
}

// v with the solid's points marked as no fluid, as every front end reads it.
pv::Grid markedField(const std::string& loc) {
    auto r = pv::openVolume(loc, {});
    pv::Grid v(r->lattice(), 3);
    pv::readMarked(*r, 0, r->lattice().dims[2], v.data.data(), pv::NanPolicy::Refuse);
    return v;
}

pv::ExtractResult linesOf(const std::string& loc) {
    const pv::FieldSet fs = pv::deriveFields(markedField(loc), pv::WChoice::parse("a"));
    return pv::extractFieldLines(fs, {});
}

}  // namespace

TEST_CASE("the wake of a turning gerris3D sphere has a vortex coreline on its axis, a still one's none", "[gerris]") {
    pvtest::requireGerris3D();
    // On the axis v = (u, 0, 0) and a = (u du/dx, 0, 0) are parallel by symmetry whether or not the sphere turns;
    // the swirl the turning surface sheds gives J complex eigenvalues there, so the axis is a vortex coreline.
    TempDir turning, still;
    const pv::ExtractResult swirl = linesOf(runTurningSphere(turning, 8.0));
    const pv::ExtractResult plain = linesOf(runTurningSphere(still, 0.0));
    const double swirlLength = axisCorelineLength(swirl, kWakeH), plainLength = axisCorelineLength(plain, kWakeH);
    INFO("turning: " << swirl.lines.size() << " lines, " << swirlLength << " of vortex coreline on the axis; still: "
                     << plain.lines.size() << " lines, " << plainLength);
    // Behind the rear (x = -0.125) to the outflow (x = 0.5): most of it, in the turning sphere's wake.
    CHECK(swirlLength > 0.3);
    CHECK(plainLength < 0.05);
}

TEST_CASE("a tiny real gerris3D run reads back as a 3D volume with the sphere filled", "[gerris]") {
    pvtest::requireGerris3D();
    TempDir dir;
    const std::string loc =
        runSphere(dir, "  OutputLocation { start = 0.05 } loc.txt points.txt { precision = %.9g }\n"
                       "  OutputLocation { step = 0.025 } steps.txt points.txt { precision = %.9g }\n");
    const pv::GerrisLocation g = pv::readGerrisLocation(loc, {});
    CHECK(g.components == 3);
    CHECK(g.lattice.dims == pv::Dims{kN, kN, kN});
    for (int a = 0; a < 3; ++a) {
        CHECK(g.lattice.origin[a] == Approx(node(0)));
        CHECK(g.lattice.spacing[a] == Approx(kH));
    }
    CHECK(g.header == "t x y z P Pmac U V W");
    REQUIRE(g.times.size() == 1);
    const std::size_t solid = pointsInsideSolidCells();
    REQUIRE(solid > 0);
    CHECK(g.filled == solid);

    auto reader = pv::openVolume(loc, {});
    CHECK(reader->components() == 3);
    CHECK(reader->lattice().dims == pv::Dims{kN, kN, kN});
    CHECK_THAT(reader->description(), Contains(std::to_string(solid) + " points inside the solid"));
    const pv::Grid v = pv::readVolume(*reader);
    REQUIRE(v.data.size() == g.values.size());
    CHECK(v.data == g.values);
    // The centre's cells are solid: exactly zero. Upstream the inflow holds; beside the sphere the flow speeds up.
    const int c = kN / 2;
    for (int q = 0; q < 3; ++q) CHECK(v.at(c, c, c)[q] == 0.f);
    CHECK(v.at(0, c, c)[0] == Approx(1).margin(0.1));
    CHECK(v.at(c, 0, c)[0] > 0.95f);

    // A file of several 3D steps cannot stack into a fourth axis, and a 3D step is no 2D frame.
    REQUIRE_THROWS_WITH(pv::openVolume(dir.file("steps.txt"), {}),
                        Contains("holds 3 time steps of 3D points; a volume is one step"));
    pv::ReaderOptions ro;
    ro.dt = 0.05;
    REQUIRE_THROWS_WITH(pv::openTimeSeries({loc, loc}, ro), Contains("holds 3D points (gerris3D)"));
}

TEST_CASE("no line of the turning gerris3D sphere's wake has a point inside the solid", "[gerris][solids]") {
    pvtest::requireGerris3D();
    TempDir dir;
    const std::string loc = runTurningSphere(dir, 8.0);
    const pv::Grid v = markedField(loc);
    std::size_t solid = 0;
    for (std::size_t q = 0; q < v.lattice.nodeCount(); ++q) solid += !std::isfinite(v.data[3 * q]);
    REQUIRE(solid > 0);
    const pv::ExtractResult r = linesOf(loc);
    // Every point lies in a cell whose 8 corners Gerris sampled: none in a cell that touches a point it skipped,
    // and so none nearer the sphere's centre than half a cell inside its surface (where Gerris' cut cells begin).
    std::size_t points = 0;
    double nearest = 1e30;
    for (const auto& l : r.lines)
        for (const auto& p : l.points) {
            ++points;
            nearest = std::min(nearest, std::hypot(p[0] + 0.25, p[1], p[2]));
            // The cells holding the point: two along an axis where it lies on a face between them.
            std::vector<int> cells[3];
            for (int a = 0; a < 3; ++a) {
                const double f = (p[a] - v.lattice.origin[a]) / kWakeH, n = std::round(f);
                if (std::abs(f - n) > 1e-6) {
                    cells[a].push_back(std::min(kWakeN - 2, int(std::floor(f))));
                    continue;
                }
                if (n <= kWakeN - 2) cells[a].push_back(int(n));
                if (n >= 1) cells[a].push_back(int(n) - 1);
            }
            bool inFluidCell = false;
            for (int i : cells[0])
                for (int j : cells[1])
                    for (int k : cells[2]) {
                        bool fluid = true;
                        for (int n = 0; n < 8; ++n)
                            fluid = fluid && std::isfinite(v.at(i + (n & 1), j + ((n >> 1) & 1), k + ((n >> 2) & 1))[0]);
                        inFluidCell = inFluidCell || fluid;
                    }
            CHECK(inFluidCell);
        }
    INFO(r.lines.size() << " lines, " << points << " points, nearest to the centre " << nearest);
    CHECK(points > 0);
    CHECK(nearest > 0.125 - 0.5 * std::sqrt(3.0) * kWakeH);
}
