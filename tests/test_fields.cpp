// Tests of the derived fields: exact derivatives of low-degree polynomials, a and b of the moving center.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/error.h"
#include "core/fields.h"
#include "core/generators.h"

namespace {

pv::Grid polynomialField(pv::Dims dims) {
    pv::Lattice L;
    L.dims = dims;
    L.origin = {-1, 0.5, 2};
    L.spacing = {0.1, 0.05, 0.2};
    pv::Grid g(L, 3);
    for (int k = 0; k < dims[2]; ++k)
        for (int j = 0; j < dims[1]; ++j)
            for (int i = 0; i < dims[0]; ++i) {
                pv::Vec3d x = L.world(i, j, k);
                float* o = g.at(i, j, k);
                o[0] = float(x[0] * x[0] * x[0] * x[0] + x[1] * x[2]);
                o[1] = float(x[1] * x[1] * x[1]);
                o[2] = float(x[2] * x[2] * x[0]);
            }
    return g;
}

}  // namespace

TEST_CASE("the Jacobian is exact for polynomials up to degree four, borders included", "[fields]") {
    pv::Grid v = polynomialField({9, 7, 6});
    pv::Grid J = pv::jacobian(v);
    const pv::Lattice& L = v.lattice;
    double worst = 0;
    for (int k = 0; k < 6; ++k)
        for (int j = 0; j < 7; ++j)
            for (int i = 0; i < 9; ++i) {
                pv::Vec3d x = L.world(i, j, k);
                double e[9] = {4 * x[0] * x[0] * x[0], x[2], x[1], 0, 3 * x[1] * x[1], 0, x[2] * x[2], 0, 2 * x[2] * x[0]};
                const float* g = J.at(i, j, k);
                for (int c = 0; c < 9; ++c) worst = std::max(worst, std::abs(g[c] - e[c]) / (1 + std::abs(e[c])));
            }
    // Only float rounding of the samples, amplified by 1/h.
    CHECK(worst < 2e-4);
}

TEST_CASE("a and b of the moving center vanish exactly on its line", "[fields]") {
    pv::Grid v = pv::generate("moving-center", {17, 17, 17});
    pv::FieldSet fa = pv::deriveFields(v, pv::WChoice::parse("a"));
    pv::FieldSet fb = pv::deriveFields(v, pv::WChoice::parse("b"));
    const pv::Lattice& L = v.lattice;
    for (int k = 0; k < 17; ++k)
        for (int j = 0; j < 17; ++j)
            for (int i = 0; i < 17; ++i) {
                pv::Vec3d x = L.world(i, j, k);
                // a = (3/2 - x - t/2, t/2 - 1/2 - y, 0), b = (y - t/2 + 1/2, 3/2 - x - t/2, 0).
                double ea[3] = {1.5 - x[0] - x[2] / 2, x[2] / 2 - 0.5 - x[1], 0};
                double eb[3] = {x[1] - x[2] / 2 + 0.5, 1.5 - x[0] - x[2] / 2, 0};
                // The fields are normalised (fields.h): w in the input's units is the stored w times wUnit.
                for (int c = 0; c < 3; ++c) {
                    REQUIRE(fa.w.at(i, j, k)[c] * fa.wUnit == Approx(ea[c]).margin(1e-5));
                    REQUIRE(fb.w.at(i, j, k)[c] * fb.wUnit == Approx(eb[c]).margin(1e-4));
                }
            }
}

TEST_CASE("vorticity and swirling strength of a solid-body rotation", "[fields]") {
    // v = (-2y, 2x, 0.5): curl = (0, 0, 4), eigenvalues +-2i and 0.
    pv::Lattice L;
    L.dims = {6, 6, 6};
    L.spacing = {0.3, 0.3, 0.3};
    pv::Grid v(L, 3);
    for (int k = 0; k < 6; ++k)
        for (int j = 0; j < 6; ++j)
            for (int i = 0; i < 6; ++i) {
                pv::Vec3d x = L.world(i, j, k);
                float* o = v.at(i, j, k);
                o[0] = float(-2 * x[1]);
                o[1] = float(2 * x[0]);
                o[2] = 0.5f;
            }
    pv::Grid J = pv::jacobian(v);
    pv::Grid w = pv::vorticityMagnitude(J), s = pv::swirlingStrength(J);
    for (std::size_t n = 0; n < L.nodeCount(); ++n) {
        REQUIRE(w.data[n] == Approx(4.0).epsilon(1e-4));
        REQUIRE(s.data[n] == Approx(2.0).epsilon(1e-4));
    }
}

TEST_CASE("a user-supplied w must sit on the lattice of v", "[fields]") {
    pv::Grid v = pv::generate("moving-center", {8, 8, 8});
    pv::Grid w = pv::generate("moving-center", {8, 8, 9});
    pv::WChoice c = pv::WChoice::parse("w.nhdr");
    REQUIRE(c.kind == pv::WChoice::File);
    CHECK_THROWS_WITH(pv::deriveFields(v, c, &w), Catch::Contains("w file 'w.nhdr' is not on the lattice of v"));
    pv::Grid same = pv::generate("moving-center", {8, 8, 8});
    pv::FieldSet fs = pv::deriveFields(v, c, &same);
    // The user's w as given, divided by its own unit, a power of two: exactly.
    REQUIRE(fs.wUnit > 0);
    std::size_t differ = 0;
    for (std::size_t n = 0; n < same.data.size(); ++n) differ += double(fs.w.data[n]) * fs.wUnit != double(same.data[n]);
    CHECK(differ == 0);
}

TEST_CASE("normalisation divides v by a power of two near its rms, and w as its kind scales", "[fields][scale]") {
    CHECK(pv::unitOf(0.75) == 1);
    CHECK(pv::unitOf(1.0) == 2);
    CHECK(pv::unitOf(3e20) == std::ldexp(1.0, 69));  // 3e20 = 0.508 * 2^69
    CHECK(pv::unitOf(0) == 1);
    CHECK(pv::unitOf(std::nan("")) == 1);
    CHECK(pv::unitOf(HUGE_VAL) == 1);
    pv::Grid v = pv::generate("moving-center", {9, 9, 9});
    for (float& x : v.data) x *= 1e30f;
    const pv::FieldSet fs = pv::deriveFields(v, pv::WChoice::parse("b"));
    CHECK(fs.vScale >= 0.5);
    CHECK(fs.vScale < 1);
    CHECK(fs.wUnit == fs.vUnit * fs.vUnit * fs.vUnit);
    CHECK(std::isfinite(fs.fScale));
    for (float x : fs.w.data) REQUIRE(std::isfinite(x));  // b = (grad a) v of 1e30 v is 1e90: held as b / vUnit^3
}
