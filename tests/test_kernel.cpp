// Tests of the shared kernel through its C++ view: Newton onto exact lines, classification, intersections.
#include <catch2/catch.hpp>

#include <random>

#include "core/dense_source.h"
#include "test_util.h"

using namespace pvk;

namespace {

pv_newton_params newtonParams(const pv::FieldSet& fs) {
    pv_newton_params np;
    np.iterations = 10;
    np.tol = 1e-5f;
    np.accept = 1e-3f;
    pv::setResidualScale(np, fs.fScale);
    np.min_rate = 0;  // every cell: these tests are about the descent
    np.max_wander = 1e30f;
    return np;
}

vec3 f3(const pv::Vec3d& a) { return vec3(float(a[0]), float(a[1]), float(a[2])); }
pv::Vec3d d3(vec3 a) { return {a.x, a.y, a.z}; }

// Newton from random seeds within one voxel of points on the exact lines; returns the worst distance.
double worstNewtonDistance(const pv::FieldSet& fs, const std::vector<pvtest::Line>& lines, int& ok, int& classRight,
                           int trials) {
    pv::DenseSource src(fs, nullptr);
    pv_grid g = src.grid();
    const pv::Lattice& L = fs.v.lattice;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1), s01(0.05, 0.95);
    double worst = 0;
    ok = classRight = 0;
    for (int n = 0; n < trials; ++n) {
        const pvtest::Line& l = lines[n % lines.size()];
        // A point on the line inside the domain: pick the parameter from the third coordinate.
        double t = L.origin[2] + s01(rng) * (L.upper()[2] - L.origin[2]);
        double s = (t - l.p[2]) / l.d[2];
        pv::Vec3d x{l.p[0] + s * l.d[0] + u(rng) * L.spacing[0], l.p[1] + s * l.d[1] + u(rng) * L.spacing[1],
                    l.p[2] + s * l.d[2] + u(rng) * L.spacing[2]};
        pv_root r = pv_newton(&src, g, newtonParams(fs), f3(x));
        if (!r.ok) continue;
        ++ok;
        int which = -1;
        worst = std::max(worst, pvtest::nearestLine(L, d3(r.x), lines, &which));
        int expected = lines[which].cls == 1 ? PV_CLASS_CORE : PV_CLASS_BIFURCATION;
        classRight += r.cls == expected;
    }
    return worst;
}

// v and w given at the 8 corners of one unit cell, for hand-built cases.
class CellSource final : public FieldSource {
public:
    pv_cell c;
    pv_cell cell(const ivec3&) const override { return c; }
    int mask(const ivec3&) const override { return 1; }
    pv_scalar_cell scalars(const ivec3&) const override { return pv_scalar_cell{}; }
    int probe(const ivec3&, int& on, int& node) const override {
        on = 1;
        node = 0;
        return 1;
    }
};

pv_grid unitGrid() {
    pv_grid g;
    g.origin = vec3(0.f);
    g.spacing = vec3(1.f);
    g.inv_spacing = vec3(1.f);
    g.dims = ivec3(2);
    return g;
}

}  // namespace

TEST_CASE("Newton lands on the exact Stuart lines from seeds within a voxel", "[kernel]") {
    pv::FieldSet fs = pv::deriveFields(pv::generate("stuart"), pv::WChoice::parse("a"));
    int ok = 0, right = 0;
    double worst = worstNewtonDistance(fs, pvtest::stuartLines(), ok, right, 300);
    CHECK(ok == 300);
    CHECK(right == ok);
    INFO("worst distance " << worst << " voxel");
    CHECK(worst <= 0.01);
}

TEST_CASE("Newton lands on the moving-center line for w = a and w = b", "[kernel]") {
    for (const char* w : {"a", "b"}) {
        pv::FieldSet fs = pv::deriveFields(pv::generate("moving-center"), pv::WChoice::parse(w));
        int ok = 0, right = 0;
        double worst = worstNewtonDistance(fs, pvtest::movingCenterLines(), ok, right, 200);
        INFO("w = " << w << ", worst distance " << worst << " voxel");
        CHECK(ok == 200);
        CHECK(right == ok);
        // The field is linear, so trilinear interpolation and central differences are exact: only float rounding.
        CHECK(worst <= 1e-3);
    }
}

TEST_CASE("Stuart cores have swirling strength 2/3", "[kernel]") {
    pv::FieldSet fs = pv::deriveFields(pv::generate("stuart"), pv::WChoice::parse("a"));
    pv::DenseSource src(fs, nullptr);
    pv_root r = pv_newton(&src, src.grid(), newtonParams(fs), vec3(2.0f, 0.01f, 2.0f));
    REQUIRE(r.ok);
    CHECK(r.cls == PV_CLASS_CORE);
    CHECK(r.swirl * fs.vUnit == Approx(2.0 / 3.0).epsilon(0.01));  // the kernel sees the normalised fields
    // The tangent of the line x = t, y = 0 is (1, 0, 1)/sqrt 2.
    CHECK(std::abs(std::abs(r.tangent.x) - 0.70710678) < 1e-3);
    CHECK(std::abs(r.tangent.y) < 1e-3);
}

TEST_CASE("eigenvalue classification on known Jacobians", "[kernel]") {
    float swirl = -1;
    // A rotation at rate 1.5 about z plus stretching along z: complex pair +-1.5i.
    CHECK(pv_classify(vec3(0, 1.5f, 0), vec3(-1.5f, 0, 0), vec3(0, 0, 0.3f), swirl) == PV_CLASS_CORE);
    CHECK(swirl == Approx(1.5).epsilon(1e-4));
    // A saddle: real eigenvalues 1, -1, 0.
    CHECK(pv_classify(vec3(1, 0, 0), vec3(0, -1, 0), vec3(0, 0, 0), swirl) == PV_CLASS_BIFURCATION);
    CHECK(swirl == 0.0f);
    // A shear (repeated eigenvalue 0) is not a vortex.
    CHECK(pv_classify(vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 0, 0), swirl) == PV_CLASS_BIFURCATION);
    // A spiral with decay: eigenvalues -0.2 +- 2i, and 0.5.
    CHECK(pv_classify(vec3(-0.2f, 2, 0), vec3(-2, -0.2f, 0), vec3(0, 0, 0.5f), swirl) == PV_CLASS_CORE);
    CHECK(swirl == Approx(2.0).epsilon(1e-4));
}

TEST_CASE("the single-equation fallback handles v3 = w3 = 0", "[kernel]") {
    // v = (1, 0, 0), w = (1, y - 0.4, 0): f1 = f2 = 0 everywhere and f3 = y - 0.4, so the pair's Gram matrix is
    // singular and only the fallback can descend to the plane y = 0.4.
    CellSource src;
    for (int n = 0; n < 8; ++n) {
        float y = float((n >> 1) & 1);
        src.c.v[n] = vec3(1, 0, 0);
        src.c.w[n] = vec3(1, y - 0.4f, 0);
    }
    src.c.ok = 1;
    pv_newton_params np;
    np.iterations = 10;
    np.tol = 1e-6f;
    np.accept = 1e-4f;
    np.f_scale = 1.0f;
    np.w_unit = 1.0f;
    np.min_rate = 0;
    np.max_wander = 10.0f;
    pv_root r = pv_newton(&src, unitGrid(), np, vec3(0.5f, 0.9f, 0.5f));
    CHECK(r.residual < 1e-5f);
    CHECK(std::abs(r.x.y - 0.4f) < 1e-5f);
    // The tangent of a root surface is undefined, so no tube can be placed there.
    CHECK(r.ok == 0);
}

TEST_CASE("step halving never accepts a step that raises the residual", "[kernel]") {
    // Accepted iterates only ever lower |f|, so from any seed the result is no worse than the seed itself.
    pv::FieldSet fs = pv::deriveFields(pv::generate("stuart"), pv::WChoice::parse("a"));
    pv::DenseSource src(fs, nullptr);
    pv_grid g = src.grid();
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> ux(-6, 3), uy(-2, 2), ut(1, 3);
    int lowered = 0;
    for (int n = 0; n < 200; ++n) {
        vec3 x(ux(rng), uy(rng), ut(rng));
        pv_newton_params np = newtonParams(fs);
        np.iterations = 0;
        float r0 = pv_newton(&src, g, np, x).residual;
        np.iterations = 10;
        float r1 = pv_newton(&src, g, np, x).residual;
        CHECK(r1 <= r0);
        lowered += r1 < r0;
    }
    CHECK(lowered > 150);
}

TEST_CASE("ray-sphere and ray-cylinder intersections", "[kernel]") {
    vec3 n;
    // Sphere of radius 1 at (0,0,5), ray from the origin along +z: enters at t = 4.
    CHECK(pv_ray_sphere(vec3(0.f), vec3(0, 0, 1), vec3(0, 0, 5), 1.0f, 0.0f, n) == Approx(4.0));
    CHECK(n.z == Approx(-1.0));
    CHECK(pv_ray_sphere(vec3(0.f), vec3(0, 0, 1), vec3(2, 0, 5), 1.0f, 0.0f, n) < 0.0f);
    // From inside the sphere the exit is the first hit past tmin.
    CHECK(pv_ray_sphere(vec3(0, 0, 5), vec3(0, 0, 1), vec3(0, 0, 5), 1.0f, 0.0f, n) == Approx(1.0));
    // Cylinder along x through (0,0,5), radius 0.5: a ray along +z hits at t = 4.5 with normal -z.
    CHECK(pv_ray_cylinder(vec3(0.f), vec3(0, 0, 1), vec3(0, 0, 5), vec3(1, 0, 0), 0.5f, 1.0f, 0.0f, n) == Approx(4.5));
    CHECK(n.z == Approx(-1.0));
    // Offset beyond the cap: miss.
    CHECK(pv_ray_cylinder(vec3(1.5f, 0, 0), vec3(0, 0, 1), vec3(0, 0, 5), vec3(1, 0, 0), 0.5f, 1.0f, 0.0f, n) < 0.0f);
    // An oblique ray enters where its distance to the axis first equals the radius.
    vec3 d = normalize(vec3(0, 1, 1));
    float t = pv_ray_cylinder(vec3(0, -5, 0), d, vec3(0, 0, 5), vec3(1, 0, 0), 0.5f, 1.0f, 0.0f, n);
    vec3 p = vec3(0, -5, 0) + d * t;
    CHECK(std::sqrt(p.y * p.y + (p.z - 5) * (p.z - 5)) == Approx(0.5).epsilon(1e-4));
    CHECK(pv_dist_to_ray(vec3(3, 4, 0), vec3(0.f), vec3(1, 0, 0)) == Approx(4.0));
}
