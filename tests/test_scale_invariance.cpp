// Property tests: v -> c v leaves the PV lines and the rendered image unchanged, for c from 1e-6 to 1e6.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "core/generators.h"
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
