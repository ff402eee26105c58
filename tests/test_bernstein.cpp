// Tests for the kernel's Bernstein face patch: it equals v x w on the face, and its hull test never culls a root.
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/extract.h"
#include "core/generators.h"
#include "core/kernel.h"
#include "core/mask.h"

using namespace pv;

namespace {

using D3 = std::array<double, 3>;

D3 cross3(const D3& a, const D3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
D3 add(const D3& a, const D3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
D3 scale(const D3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double norm(const D3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }
D3 toD3(const pvk::vec3& v) { return {v.x, v.y, v.z}; }

// A face's corner values in the kernel's order (corner a + 2b at face coordinates (a, b)), as the floats the
// kernel sees, and the reference evaluation of v x w on it in double: bilinear v, bilinear w, their cross product.
struct Face {
    pvk::vec3 v[4], w[4];

    D3 bilinear(const pvk::vec3 c[4], double u, double t) const {
        D3 r{0, 0, 0};
        const double wt[4] = {(1 - u) * (1 - t), u * (1 - t), (1 - u) * t, u * t};
        for (int n = 0; n < 4; ++n) r = add(r, scale(toD3(c[n]), wt[n]));
        return r;
    }
    D3 f(double u, double t) const { return cross3(bilinear(v, u, t), bilinear(w, u, t)); }
    // d/du and d/dt of f, by the product rule on the bilinear factors.
    void df(double u, double t, D3& fu, D3& ft) const {
        D3 V = bilinear(v, u, t), W = bilinear(w, u, t);
        auto du = [&](const pvk::vec3 c[4]) {
            return add(scale(add(toD3(c[1]), scale(toD3(c[0]), -1)), 1 - t), scale(add(toD3(c[3]), scale(toD3(c[2]), -1)), t));
        };
        auto dt = [&](const pvk::vec3 c[4]) {
            return add(scale(add(toD3(c[2]), scale(toD3(c[0]), -1)), 1 - u), scale(add(toD3(c[3]), scale(toD3(c[1]), -1)), u));
        };
        fu = add(cross3(du(v), W), cross3(V, du(w)));
        ft = add(cross3(dt(v), W), cross3(V, dt(w)));
    }
    double scaleOf() const {
        double mv = 0, mw = 0;
        for (int n = 0; n < 4; ++n) {
            mv = std::max(mv, norm(toD3(v[n])));
            mw = std::max(mw, norm(toD3(w[n])));
        }
        return mv * mw;
    }
    bool filterKeeps() const {
        pvk::vec3 vv[4] = {v[0], v[1], v[2], v[3]}, ww[4] = {w[0], w[1], w[2], w[3]};
        return pvk::pv_face_may_vanish(pvk::pv_face_control_points(vv, ww));
    }
};

// The independent root finder: a dense sample of |f| on the face, then Gauss-Newton in double on the bilinear
// cross product itself from every local minimum. Never looks at the Bernstein patch. Returns the roots found in
// the closed face (to 1e-9), with |f| <= 1e-11 times the face's |v| |w|.
std::vector<std::array<double, 2>> independentRoots(const Face& fc) {
    const int N = 12;
    double s = fc.scaleOf();
    std::vector<std::array<double, 2>> roots;
    if (s == 0) return roots;
    double g[N + 1][N + 1];
    for (int j = 0; j <= N; ++j)
        for (int i = 0; i <= N; ++i) g[j][i] = norm(fc.f(double(i) / N, double(j) / N));
    for (int j = 0; j <= N; ++j)
        for (int i = 0; i <= N; ++i) {
            bool localMin = true;
            for (int dj = -1; dj <= 1 && localMin; ++dj)
                for (int di = -1; di <= 1; ++di) {
                    int a = i + di, b = j + dj;
                    if (a < 0 || b < 0 || a > N || b > N || (di == 0 && dj == 0)) continue;
                    if (g[b][a] < g[j][i]) { localMin = false; break; }
                }
            if (!localMin) continue;
            double u = double(i) / N, t = double(j) / N;
            for (int it = 0; it < 40; ++it) {
                D3 f = fc.f(u, t), fu, ft;
                fc.df(u, t, fu, ft);
                double aa = fu[0] * fu[0] + fu[1] * fu[1] + fu[2] * fu[2];
                double ab = fu[0] * ft[0] + fu[1] * ft[1] + fu[2] * ft[2];
                double bb = ft[0] * ft[0] + ft[1] * ft[1] + ft[2] * ft[2];
                double af = fu[0] * f[0] + fu[1] * f[1] + fu[2] * f[2];
                double bf = ft[0] * f[0] + ft[1] * f[1] + ft[2] * f[2];
                double det = aa * bb - ab * ab;
                if (!(det > 1e-24 * s * s * s * s)) break;
                double du = -(bb * af - ab * bf) / det, dt = -(aa * bf - ab * af) / det;
                // Damped so a far seed cannot jump across the face.
                double len = std::hypot(du, dt);
                if (len > 0.25) { du *= 0.25 / len; dt *= 0.25 / len; }
                u += du;
                t += dt;
                if (u < -0.5 || u > 1.5 || t < -0.5 || t > 1.5) break;
            }
            const double eps = 1e-9;
            if (u < -eps || u > 1 + eps || t < -eps || t > 1 + eps) continue;
            if (norm(fc.f(u, t)) > 1e-11 * s) continue;
            bool dup = false;
            for (const auto& r : roots) dup = dup || std::hypot(r[0] - u, r[1] - t) < 1e-6;
            if (!dup) roots.push_back({u, t});
        }
    return roots;
}

pvk::vec3 randomVec(std::mt19937& rng) {
    std::uniform_real_distribution<float> d(-1.f, 1.f);
    return pvk::vec3(d(rng), d(rng), d(rng));
}

Face randomFace(std::mt19937& rng) {
    Face f;
    for (int n = 0; n < 4; ++n) { f.v[n] = randomVec(rng); f.w[n] = randomVec(rng); }
    return f;
}

// A random face with a root planted at an interior point: w is shifted by a constant so that w = lambda v there.
Face plantedFace(std::mt19937& rng) {
    Face f = randomFace(rng);
    std::uniform_real_distribution<double> pos(0.05, 0.95), lam(0.3, 2.0);
    std::bernoulli_distribution neg(0.5);
    double u = pos(rng), t = pos(rng), l = lam(rng) * (neg(rng) ? -1 : 1);
    D3 shift = add(scale(f.bilinear(f.v, u, t), l), scale(f.bilinear(f.w, u, t), -1));
    for (int n = 0; n < 4; ++n)
        f.w[n] = pvk::vec3(float(f.w[n].x + shift[0]), float(f.w[n].y + shift[1]), float(f.w[n].z + shift[2]));
    return f;
}

Face latticeFace(const FieldSet& fs, int axis, int i, int j, int k) {
    Face f;
    faceCorners(fs, axis, i, j, k, f.v, f.w);
    return f;
}

// Calls fn(axis, i, j, k) for every face of the lattice.
template <class Fn>
void forEachFace(const Dims& n, Fn&& fn) {
    for (int a = 0; a < 3; ++a)
        for (int k = 0; k < (a == 2 ? n[2] : n[2] - 1); ++k)
            for (int j = 0; j < (a == 1 ? n[1] : n[1] - 1); ++j)
                for (int i = 0; i < (a == 0 ? n[0] : n[0] - 1); ++i) fn(a, i, j, k);
}

}  // namespace

TEST_CASE("The Bernstein patch equals v x w of the bilinear fields on the face", "[bernstein]") {
    std::mt19937 rng(20240611);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    double worst = 0;
    for (int n = 0; n < 2000; ++n) {
        Face fc = randomFace(rng);
        // Scaled corners: the agreement must be relative, not only for values of order one.
        float sv = float(std::pow(10.0, 4 * unit(rng) - 2)), sw = float(std::pow(10.0, 4 * unit(rng) - 2));
        for (int c = 0; c < 4; ++c) { fc.v[c] = fc.v[c] * sv; fc.w[c] = fc.w[c] * sw; }
        pvk::pv_face_bez p = pvk::pv_face_control_points(fc.v, fc.w);
        double s = fc.scaleOf();
        for (int q = 0; q < 8; ++q) {
            double u = unit(rng), t = unit(rng);
            if (q == 0) { u = 0; t = 0; }
            if (q == 1) { u = 1; t = 1; }
            D3 ref = fc.f(u, t);
            D3 got = toD3(pvk::pv_face_eval(p, float(u), float(t)));
            double err = norm(add(got, scale(ref, -1))) / s;
            worst = std::max(worst, err);
        }
    }
    INFO("worst relative error " << worst);
    // A few dozen float roundings of products of order |v| |w|.
    REQUIRE(worst < 2e-6);
}

// Roots closer than this to a face's border (in face units) are a float rounding away from the neighbouring face:
// for those, the property is that some face at the root survives, not necessarily this one.
const double kBorder = 1e-6;

bool interior(const std::array<double, 2>& r) {
    return r[0] > kBorder && r[0] < 1 - kBorder && r[1] > kBorder && r[1] < 1 - kBorder;
}

TEST_CASE("The Bernstein filter keeps every random face with a root", "[bernstein]") {
    std::mt19937 rng(7);
    int planted = 0, plantedFound = 0, randomWithRoot = 0, culled = 0, rootless = 0;
    for (int n = 0; n < 3000; ++n) {
        Face fc = plantedFace(rng);
        ++planted;
        auto roots = independentRoots(fc);
        bool any = false;
        for (const auto& r : roots) any = any || interior(r);
        if (!any) continue;
        ++plantedFound;
        INFO("planted face " << n);
        REQUIRE(fc.filterKeeps());
    }
    for (int n = 0; n < 3000; ++n) {
        Face fc = randomFace(rng);
        auto roots = independentRoots(fc);
        bool any = false;
        for (const auto& r : roots) any = any || interior(r);
        if (any) {
            ++randomWithRoot;
            INFO("random face " << n);
            REQUIRE(fc.filterKeeps());
        } else {
            ++rootless;
            culled += !fc.filterKeeps();
        }
    }
    // Not vacuous: the independent method finds (nearly) every planted root, many random faces have roots,
    // and the filter does cull some of the faces without one.
    INFO("planted " << planted << " found " << plantedFound << "; random with root " << randomWithRoot << ", rootless "
                    << rootless << " of which culled " << culled);
    CHECK(plantedFound >= planted * 95 / 100);
    CHECK(randomWithRoot >= 100);
    CHECK(culled >= 40);
}

TEST_CASE("The Bernstein filter keeps every data-set face with a root, and every face extractLines uses", "[bernstein]") {
    struct Case {
        const char* name;
        const char* w;
        Dims dims;
        int minFacesWithRoots;
    };
    const Case cases[] = {
        {"stuart", "a", {24, 24, 24}, 40},
        {"moving-center", "a", {20, 20, 20}, 15},
        {"moving-center", "b", {20, 20, 20}, 15},
        {"abc", "a", {20, 20, 20}, 100},
    };
    for (const Case& c : cases) {
        INFO(c.name << " w = " << c.w);
        FieldSet fs = deriveFields(generate(c.name, c.dims), WChoice::parse(c.w));
        FaceFlags ff = computeFaceFlags(fs);
        // Whether any face within `eps` voxels of voxel point q was kept (and how many there are).
        auto keptNear = [&](const double q[3], double eps, int& containing) {
            bool kept = false;
            containing = 0;
            for (int a = 0; a < 3; ++a) {
                int n = int(std::round(q[a]));
                if (std::abs(q[a] - n) > eps || n < 0 || n > c.dims[a] - 1) continue;
                int b = (a + 1) % 3, d = (a + 2) % 3;
                for (int cb = int(std::floor(q[b] - eps)); cb <= int(std::floor(q[b] + eps)); ++cb)
                    for (int cd = int(std::floor(q[d] - eps)); cd <= int(std::floor(q[d] + eps)); ++cd) {
                        if (cb < 0 || cd < 0 || cb > c.dims[b] - 2 || cd > c.dims[d] - 2) continue;
                        int idx[3];
                        idx[a] = n; idx[b] = cb; idx[d] = cd;
                        ++containing;
                        kept = kept || ff.mayVanish(a, idx[0], idx[1], idx[2]);
                    }
            }
            return kept;
        };

        int withRoots = 0, nearBorder = 0;
        forEachFace(c.dims, [&](int a, int i, int j, int k) {
            Face fc = latticeFace(fs, a, i, j, k);
            for (const auto& r : independentRoots(fc)) {
                INFO("face axis " << a << " at " << i << " " << j << " " << k << ", root at " << r[0] << " " << r[1]);
                if (interior(r)) {
                    ++withRoots;
                    REQUIRE(ff.mayVanish(a, i, j, k));
                } else {
                    ++nearBorder;
                    int ua = a == 0 ? 1 : 0, va = a == 2 ? 1 : 2;
                    double q[3] = {double(i), double(j), double(k)};
                    q[ua] += r[0];
                    q[va] += r[1];
                    int containing = 0;
                    REQUIRE(keptNear(q, kBorder, containing));
                }
            }
        });
        INFO(withRoots << " interior roots, " << nearBorder << " within " << kBorder << " of a face border");
        CHECK(withRoots >= c.minFacesWithRoots);

        // Every extracted point lies on a face the filter kept (a point on a cell edge lies on several).
        ExtractResult r = extractLines(fs, ff);
        REQUIRE(r.facePoints > 0);
        const Lattice& L = fs.v.lattice;
        for (const PolyLine& l : r.lines)
            for (const Vec3d& p : l.points) {
                double q[3];
                for (int a = 0; a < 3; ++a) q[a] = (p[a] - L.origin[a]) / L.spacing[a];
                INFO("point at voxel " << q[0] << " " << q[1] << " " << q[2]);
                int containing = 0;
                REQUIRE(keptNear(q, 1e-9, containing));
                REQUIRE(containing >= 1);
            }
    }
}
