// Property tests: v -> c v leaves the PV lines and the rendered image unchanged, for c from 1e-30 to 1e30, in the
// library and through the CLI.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <string>

#include "cli_run.h"
#include "core/generators.h"
#include "render/png_write.h"
#include "scale_check.h"

namespace {

// A swirling jet: v = (-y W, x W, 1) with W = 1 / (1 + r^2). Its v || b solution is the axis alone:
// b = W^3 (y, -x, 0), so v x b = W^3 (x, y, 0) vanishes nowhere else.
pv::Grid helix(int n) {
    pv::Lattice L;
    L.dims = {n, n, n};
    L.origin = {-1, -1, 0};
    L.spacing = {2.0 / (n - 1), 2.0 / (n - 1), 2.0 / (n - 1)};
    pv::Grid g(L, 3);
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const pv::Vec3d x = L.world(i, j, k);
                const double w = 1 / (1 + x[0] * x[0] + x[1] * x[1]);
                float* p = g.at(i, j, k);
                p[0] = float(-x[1] * w);
                p[1] = float(x[0] * w);
                p[2] = 1.f;
            }
    return g;
}

struct Case {
    std::string name, w;
    int dims;
};

pv::Grid input(const Case& c) {
    return c.name == "helix" ? helix(c.dims) : pv::generate(c.name, {c.dims, c.dims, c.dims});
}

void checkScaling(const Case& cs) { pvtest::checkScaling(input(cs), cs.w, cs.name); }

// The POINTS of a legacy VTK polydata file as `pvcast extract` writes them.
std::vector<pv::Vec3d> vtkPoints(const std::string& path) {
    std::istringstream in(pvtest::slurp(path));
    std::string word;
    while (in >> word && word != "POINTS") {}
    std::size_t n = 0;
    in >> n >> word;
    std::vector<pv::Vec3d> p(n);
    for (auto& x : p) in >> x[0] >> x[1] >> x[2];
    return p;
}

}  // namespace

TEST_CASE("v -> c v gives the same lines and images: stuart", "[scale]") { checkScaling({"stuart", "a", 40}); }
TEST_CASE("v -> c v gives the same lines and images: moving-center", "[scale]") {
    checkScaling({"moving-center", "a", 32});
    checkScaling({"moving-center", "b", 32});
}
TEST_CASE("v -> c v gives the same lines and images: tornado", "[scale]") { checkScaling({"tornado", "a", 40}); }
TEST_CASE("v -> c v gives the same lines and images: abc", "[scale]") { checkScaling({"abc", "a", 32}); }
TEST_CASE("v -> c v gives the same lines and images: borromean", "[scale]") { checkScaling({"borromean", "a", 40}); }
TEST_CASE("v -> c v gives the same lines and images: helix with w = b", "[scale]") {
    checkScaling({"helix", "b", 32});
}

TEST_CASE("the helix's v || b solution is its axis, one line", "[scale]") {
    const pv::Grid v = helix(32);
    const pv::FieldSet fs = pv::deriveFields(v, pv::WChoice::parse("b"));
    const pv::ExtractResult r = pv::extractLines(fs, pv::computeFaceFlags(fs));
    REQUIRE(r.lines.size() == 1);
    double worst = 0;
    for (const pv::Vec3d& p : r.lines[0].points) worst = std::max(worst, std::hypot(p[0], p[1]) / v.lattice.spacing[0]);
    CHECK(worst < 1e-3);
    CHECK(r.lines[0].points.size() >= 31);  // it crosses every z plane of cells
}

TEST_CASE("the CLI extracts and renders c v as v, for c from 1e-30 to 1e37", "[scale][cli]") {
    pvtest::Scratch s;
    const pv::Grid v = pv::generate("stuart", {32, 32, 32});
    const pv::Lattice& L = v.lattice;
    std::ostringstream geometry;
    geometry.precision(17);
    geometry << " --dims 32 32 32 --spacing " << L.spacing[0] << " " << L.spacing[1] << " " << L.spacing[2] << " --origin "
             << L.origin[0] << " " << L.origin[1] << " " << L.origin[2];
    auto run = [&](double c, const std::string& name) {
        pvtest::writeFloats(s / (name + ".raw"), pvtest::scaled(v, c).data);
        const std::string in = (s / (name + ".raw")) + geometry.str();
        REQUIRE(pvtest::pvcast(s, "extract " + in + " -q -o " + (s / (name + ".vtk"))).status == 0);
        REQUIRE(pvtest::pvcast(s, "render " + in + " --backend cpu --width 96 --height 72 --dvr on -q -o " + (s / (name + ".png"))).status == 0);
    };
    run(1, "ref");
    const std::vector<pv::Vec3d> ref = vtkPoints(s / "ref.vtk");
    int w = 0, h = 0;
    const std::vector<std::uint8_t> refImage = pv::readPng(s / "ref.png", w, h);
    REQUIRE(ref.size() > 30);
    for (double c : {std::ldexp(1.0, -60), std::ldexp(1.0, 100)}) {
        INFO("v scaled by " << c);
        run(c, "pow2");
        CHECK(vtkPoints(s / "pow2.vtk") == ref);
        CHECK(pvtest::slurp(s / "pow2.png") == pvtest::slurp(s / "ref.png"));
    }
    // At 1e15 and beyond (and 1e-15 and below) v x w overflowed or vanished: 0 lines; at 1e38 the render failed on
    // a --color-range nobody gave.
    for (double c : {1e-30, 1e-15, 1e15, 1e30, 1e37}) {
        INFO("v scaled by " << c);
        run(c, "dec");
        // Every point but 1 in 100 within 0.01 voxel of one of v's (one rounding of each sample moves roots a little).
        const std::vector<pv::Vec3d> p = vtkPoints(s / "dec.vtk");
        CHECK(std::abs(double(p.size()) - double(ref.size())) <= double(ref.size()) / 100);
        std::size_t unmatched = 0;
        for (const pv::Vec3d& x : p) {
            double best = 1e30;
            for (const pv::Vec3d& y : ref) {
                double d = 0;
                for (int a = 0; a < 3; ++a) d = std::max(d, std::abs(x[a] - y[a]) / L.spacing[a]);
                best = std::min(best, d);
            }
            unmatched += best >= 0.01;
        }
        CHECK(unmatched <= p.size() / 100);
        const std::vector<std::uint8_t> img = pv::readPng(s / "dec.png", w, h);
        REQUIRE(img.size() == refImage.size());
        // Pixels may move by one level (the context's default top, a quantile, moves with the rounding of the few
        // nodes near it); more than that in 1 pixel of 100 at most.
        std::size_t differ = 0, off = 0;
        for (std::size_t i = 0; i < img.size(); i += 4) {
            int worst = 0;
            for (int q = 0; q < 4; ++q) worst = std::max(worst, std::abs(int(img[i + q]) - int(refImage[i + q])));
            differ += worst > 1;
            off += worst > 0;
        }
        INFO(off << " pixels off by one level");
        CHECK(differ <= img.size() / 4 / 100);
    }
}
