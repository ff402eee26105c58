// The Gerris reader on 3D points: a tiny real gerris3D run around a sphere, read back as one volume step.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>

#include "converter/gerris_location.h"
#include "converter/volume_reader.h"
#include "core/error.h"
#include "gerris_util.h"

using Catch::Contains;

namespace {

using pvtest::TempDir;

// One unit box at uniform level 4 (h = 1/16), a sphere of radius 0.2 at the centre (an expression: gerris3D
// compiles it, which needs libgfs-dev), U = 1 from the left, sampled at the level's 16^3 cell centres.
const int kLevel = 4, kN = 1 << kLevel;
const double kH = 1.0 / kN, kR = 0.2;
double node(int i) { return -0.5 + (i + 0.5) * kH; }

void requireGerris3D() {
    pvtest::requireGerris("gerris3D");
    if (std::system("pkg-config --exists gerris3D") == 0) return;
    WARN("libgfs-dev is not installed: gerris3D cannot compile the sphere");
    std::cout << "SKIP: libgfs-dev is not installed (apt-get install libgfs-dev)" << std::endl;
    std::exit(77);
}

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

}  // namespace

TEST_CASE("a tiny real gerris3D run reads back as a 3D volume with the sphere filled", "[gerris]") {
    requireGerris3D();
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
