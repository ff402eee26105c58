// Tests of the tricubic Catmull-Rom reconstruction (shaders/pv_cubic.h) and of the polish that uses it.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "core/dense_source.h"
#include "render/render_options.h"
#include "test_util.h"

using namespace pvk;

namespace {

// A quadratic per component: c + b . x + x^T A x, with its exact gradient.
struct Quadratic {
    double c[3], b[3][3], A[3][3][3];
    explicit Quadratic(std::mt19937& rng) {
        std::uniform_real_distribution<double> u(-1, 1);
        for (int k = 0; k < 3; ++k) {
            c[k] = u(rng);
            for (int i = 0; i < 3; ++i) {
                b[k][i] = u(rng);
                for (int j = 0; j < 3; ++j) A[k][i][j] = u(rng);
            }
        }
    }
    double value(int k, const pv::Vec3d& x) const {
        double s = c[k];
        for (int i = 0; i < 3; ++i) {
            s += b[k][i] * x[i];
            for (int j = 0; j < 3; ++j) s += A[k][i][j] * x[i] * x[j];
        }
        return s;
    }
    double grad(int k, int i, const pv::Vec3d& x) const {
        double s = b[k][i];
        for (int j = 0; j < 3; ++j) s += (A[k][i][j] + A[k][j][i]) * x[j];
        return s;
    }
};

// v and w sampled from two functions on an anisotropic lattice.
template <class F, class G>
pv::FieldSet sampled(const pv::Lattice& L, F v, G w) {
    pv::FieldSet fs;
    fs.v = pv::Grid(L, 3);
    fs.w = pv::Grid(L, 3);
    fs.context = pv::Grid(L, 1);
    for (int k = 0; k < L.dims[2]; ++k)
        for (int j = 0; j < L.dims[1]; ++j)
            for (int i = 0; i < L.dims[0]; ++i) {
                const pv::Vec3d x = L.world(i, j, k);
                for (int c = 0; c < 3; ++c) {
                    fs.v.at(i, j, k)[c] = float(v(c, x));
                    fs.w.at(i, j, k)[c] = float(w(c, x));
                }
            }
    return fs;
}

pv::Lattice lattice() {
    pv::Lattice L;
    L.dims = {6, 5, 7};
    L.spacing = {0.5, 0.8, 0.3};
    L.origin = {-1.0, 0.5, 2.0};
    return L;
}

}  // namespace

TEST_CASE("Catmull-Rom reproduces quadratic fields and their gradients, border cells included", "[cubic]") {
    std::mt19937 rng(17);
    Quadratic qv(rng), qw(rng);
    const pv::Lattice L = lattice();
    pv::FieldSet fs = sampled(L, [&](int c, const pv::Vec3d& x) { return qv.value(c, x); },
                              [&](int c, const pv::Vec3d& x) { return qw.value(c, x); });
    pv::DenseSource src(fs, nullptr);
    const pv_grid g = src.grid();
    std::uniform_real_distribution<double> u(0, 1);
    double worst = 0;
    for (int n = 0; n < 500; ++n) {
        pv::Vec3d x;
        for (int a = 0; a < 3; ++a) x[a] = L.origin[a] + u(rng) * (L.dims[a] - 1) * L.spacing[a];
        pv_sample s;
        REQUIRE(pv_cubic_sample(&src, g, vec3(float(x[0]), float(x[1]), float(x[2])), 1.0f, s));
        for (int c = 0; c < 3; ++c) {
            worst = std::max(worst, std::abs(s.v[c] - qv.value(c, x)));
            worst = std::max(worst, std::abs(s.w[c] - qw.value(c, x)));
            for (int i = 0; i < 3; ++i) {
                worst = std::max(worst, std::abs(s.dv[i][c] - qv.grad(c, i, x)));
                worst = std::max(worst, std::abs(s.dw[i][c] - qw.grad(c, i, x)));
            }
        }
    }
    INFO("largest error " << worst);
    CHECK(worst < 1e-4);  // float arithmetic on values of order 10
}

TEST_CASE("the cubic reconstruction is C1 across cell faces where the trilinear one is not", "[cubic]") {
    const pv::Lattice L = lattice();
    auto f = [](int c, const pv::Vec3d& x) { return std::sin(1.3 * x[0] + c) * std::cos(0.7 * x[1] - c) + std::sin(2.1 * x[2]); };
    pv::FieldSet fs = sampled(L, f, f);
    pv::DenseSource src(fs, nullptr);
    const pv_grid g = src.grid();
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(0.f, 1.f);
    double cubicJump = 0, linearJump = 0;
    for (int n = 0; n < 200; ++n) {
        // A point on the face between cells c and c + e_a, seen from both: t_a = 1 in c, t_a = 0 in c + e_a.
        const int a = n % 3;
        ivec3 c(1 + int(u(rng) * 2.99f), 1 + int(u(rng) * 1.99f), 1 + int(u(rng) * 3.99f));
        vec3 t(u(rng), u(rng), u(rng));
        ivec3 c2 = c;
        c2[a] += 1;
        vec3 t1 = t, t2 = t;
        t1[a] = 1.0f;
        t2[a] = 0.0f;
        pv_sample s1, s2;
        REQUIRE(pv_cubic_sample_cell(&src, g.dims, c, t1, g.inv_spacing, 1.0f, s1));
        REQUIRE(pv_cubic_sample_cell(&src, g.dims, c2, t2, g.inv_spacing, 1.0f, s2));
        pv_sample l1 = pv_trilinear(src.cell(c), t1, g.inv_spacing), l2 = pv_trilinear(src.cell(c2), t2, g.inv_spacing);
        for (int k = 0; k < 3; ++k) {
            cubicJump = std::max(cubicJump, double(std::abs(s1.v[k] - s2.v[k])));
            for (int i = 0; i < 3; ++i) {
                cubicJump = std::max(cubicJump, double(std::abs(s1.dv[i][k] - s2.dv[i][k])));
                linearJump = std::max(linearJump, double(std::abs(l1.dv[i][k] - l2.dv[i][k])));
            }
        }
    }
    INFO("largest jump across a face: cubic " << cubicJump << ", trilinear gradient " << linearJump);
    CHECK(cubicJump < 1e-5);
    CHECK(linearJump > 1e-2);  // the comparison can fail: trilinear gradients do jump
}

TEST_CASE("the cubic polish moves Newton's trilinear roots by a small fraction of a voxel", "[cubic]") {
    for (const char* w : {"a", "b"}) {
        pv::FieldSet fs = pv::deriveFields(pv::generate("stuart", {64, 64, 64}), pv::WChoice::parse(w));
        pv::RenderOptions o;
        o.cubic = true;
        pv_render_params p = pv::makeRenderParams(o, fs);
        pv::DenseSource src(fs, nullptr);
        const pv_grid g = src.grid();
        const pv::Lattice& L = fs.v.lattice;
        std::mt19937 rng(9);
        std::uniform_real_distribution<double> u(-1, 1), s01(0.05, 0.95);
        int polished = 0;
        double worst = 0;
        const std::vector<pvtest::Line> lines = pvtest::stuartLines();  // by value: a reference into it would dangle
        for (int n = 0; n < 300; ++n) {
            const pvtest::Line& l = lines[std::size_t(n % 3)];
            double t = L.origin[2] + s01(rng) * (L.upper()[2] - L.origin[2]);
            vec3 x(float(l.p[0] + t + u(rng) * L.spacing[0]), float(u(rng) * L.spacing[1]), float(t + u(rng) * L.spacing[2]));
            pv_root r = pv_newton(&src, g, p.newton, x);
            if (!r.ok) continue;
            ++polished;
            vec3 moved = (r.x - r.x_lin) * g.inv_spacing;
            worst = std::max(worst, double(length(moved)));
        }
        INFO("w = " << w << ": " << polished << " roots, largest polish " << worst << " voxel");
        CHECK(polished > 200);
        CHECK(worst < 0.1);
    }
}
