// Row-wise finite differences: each stencil form runs over a contiguous run of floats, so the loops vectorise.
#include "core/jacobian_rows.h"

#include <cmath>
#include <vector>

#include "core/kernel.h"

namespace pv {

namespace {

// The stencil forms of one axis. Fourth order, because second-order differences put the Stuart lines several
// hundredths of a voxel off; fourth order keeps them within the 0.01 voxel tests/test_extract.cpp asserts. Axes
// shorter than 5 nodes fall back to second order.
enum Stencil { Central4, First4, Second4, Last4, NextToLast4, Central2, Fwd1, Bwd1, Fwd2, Bwd2 };

Stencil stencilFor(int i, int n) {
    if (n < 5) {
        if (i >= 1 && i <= n - 2) return Central2;
        if (n == 2) return i == 0 ? Fwd1 : Bwd1;
        return i == 0 ? Fwd2 : Bwd2;
    }
    if (i >= 2 && i <= n - 3) return Central4;
    if (i == 0) return First4;
    if (i == 1) return Second4;
    return i == n - 1 ? Last4 : NextToLast4;
}

// d/dx along one axis for `count` consecutive floats starting at p, neighbours s floats apart, in double.
template <Stencil S>
void applyRun(const float* __restrict p, std::ptrdiff_t s, int count, double h, float* __restrict out) {
    for (int q = 0; q < count; ++q) {
        auto f = [&](int off) { return double(p[q + off * s]); };
        double d;
        if constexpr (S == Central4) d = (f(-2) - 8 * f(-1) + 8 * f(1) - f(2)) / (12 * h);
        else if constexpr (S == First4) d = (-25 * f(0) + 48 * f(1) - 36 * f(2) + 16 * f(3) - 3 * f(4)) / (12 * h);
        else if constexpr (S == Second4) d = (-3 * f(-1) - 10 * f(0) + 18 * f(1) - 6 * f(2) + f(3)) / (12 * h);
        else if constexpr (S == Last4) d = (25 * f(0) - 48 * f(-1) + 36 * f(-2) - 16 * f(-3) + 3 * f(-4)) / (12 * h);
        else if constexpr (S == NextToLast4) d = (3 * f(1) + 10 * f(0) - 18 * f(-1) + 6 * f(-2) - f(-3)) / (12 * h);
        else if constexpr (S == Central2) d = (f(1) - f(-1)) / (2 * h);
        else if constexpr (S == Fwd1) d = (f(1) - f(0)) / h;
        else if constexpr (S == Bwd1) d = (f(0) - f(-1)) / h;
        else if constexpr (S == Fwd2) d = (-3 * f(0) + 4 * f(1) - f(2)) / (2 * h);
        else d = (3 * f(0) - 4 * f(-1) + f(-2)) / (2 * h);
        out[q] = float(d);
    }
}

void applyRun(Stencil st, const float* p, std::ptrdiff_t s, int count, double h, float* out) {
    switch (st) {
        case Central4: return applyRun<Central4>(p, s, count, h, out);
        case First4: return applyRun<First4>(p, s, count, h, out);
        case Second4: return applyRun<Second4>(p, s, count, h, out);
        case Last4: return applyRun<Last4>(p, s, count, h, out);
        case NextToLast4: return applyRun<NextToLast4>(p, s, count, h, out);
        case Central2: return applyRun<Central2>(p, s, count, h, out);
        case Fwd1: return applyRun<Fwd1>(p, s, count, h, out);
        case Bwd1: return applyRun<Bwd1>(p, s, count, h, out);
        case Fwd2: return applyRun<Fwd2>(p, s, count, h, out);
        case Bwd2: return applyRun<Bwd2>(p, s, count, h, out);
    }
}

inline bool finite3(const float* p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }

// d/dx_axis at node n (whole-lattice indices) from the flow nodes within two of it only: where the stencil of
// stencilFor reads a node that is no fluid (NaN, README "Solids"), the widest difference that stays in the fluid,
// second order at most, as a wall-resolving solver's own. No such pair or neighbour leaves the derivative NaN.
// The reach stays within the two nodes the converter's windows hold beyond the derived range.
void fluidDerivative(const FieldBox& v, int axis, const int n[3], double h, float* out) {
    const float* p = v.at(n[0], n[1], n[2]);
    if (!finite3(p)) return;
    const std::ptrdiff_t s = axis == 0 ? 3 : axis == 1 ? std::ptrdiff_t(3) * v.size[0]
                                                      : std::ptrdiff_t(3) * v.size[0] * v.size[1];
    auto ok = [&](int off) {
        const int m = n[axis] + off;
        return m >= 0 && m < v.whole[axis] && finite3(p + off * s);
    };
    const bool m2 = ok(-2), m1 = ok(-1), p1 = ok(1), p2 = ok(2);
    auto f = [&](int off, int c) { return double(p[off * s + c]); };
    for (int c = 0; c < 3; ++c) {
        double d;
        if (m1 && p1) d = (f(1, c) - f(-1, c)) / (2 * h);
        else if (p1 && p2) d = (-3 * f(0, c) + 4 * f(1, c) - f(2, c)) / (2 * h);
        else if (m1 && m2) d = (3 * f(0, c) - 4 * f(-1, c) + f(-2, c)) / (2 * h);
        else if (p1) d = (f(1, c) - f(0, c)) / h;
        else if (m1) d = (f(0, c) - f(-1, c)) / h;
        else return;
        out[c] = float(d);
    }
}

}  // namespace

void jacobianRow(const FieldBox& v, const Vec3d& spacing, int j, int k, int i0, int i1, float* M) {
    const int count = i1 - i0, floats = 3 * count;
    const Dims& n = v.whole;
    // d[a] holds dv/dx_a for the run, 3 floats per node; interleaved into M at the end.
    thread_local std::vector<float> scratch;
    scratch.resize(std::size_t(3 * floats));
    float* d[3] = {scratch.data(), scratch.data() + floats, scratch.data() + 2 * floats};
    const float* p = v.at(i0, j, k);
    const std::ptrdiff_t sy = std::ptrdiff_t(3) * v.size[0], sz = sy * v.size[1];
    // Along x the form changes within the row: the interior in one run, the border nodes one at a time.
    int c0 = n[0] >= 5 ? std::max(i0, 2) : i1, c1 = n[0] >= 5 ? std::min(i1, n[0] - 2) : i1;
    if (c0 > c1) c0 = c1 = i1;
    for (int i = i0; i < i1;) {
        if (i == c0 && c1 > c0) {
            applyRun(Central4, p + 3 * (i - i0), 3, 3 * (c1 - c0), spacing[0], d[0] + 3 * (i - i0));
            i = c1;
        } else {
            applyRun(stencilFor(i, n[0]), p + 3 * (i - i0), 3, 3, spacing[0], d[0] + 3 * (i - i0));
            ++i;
        }
    }
    applyRun(stencilFor(j, n[1]), p, sy, floats, spacing[1], d[1]);
    applyRun(stencilFor(k, n[2]), p, sz, floats, spacing[2], d[2]);
    // A stencil that read a node of a solid gave NaN: only there, differences within the fluid instead.
    for (int a = 0; a < 3; ++a)
        for (int q = 0; q < count; ++q)
            if (!finite3(d[a] + 3 * q)) {
                const int node[3] = {i0 + q, j, k};
                fluidDerivative(v, a, node, spacing[a], d[a] + 3 * q);
            }
    for (int q = 0; q < count; ++q)
        for (int c = 0; c < 3; ++c)
            for (int a = 0; a < 3; ++a) M[9 * q + 3 * c + a] = d[a][3 * q + c];
}

float vorticityOf(const float* M) {
    float wx = M[7] - M[5], wy = M[2] - M[6], wz = M[3] - M[1];
    return std::sqrt(wx * wx + wy * wy + wz * wz);
}

float swirlOf(const float* M) {
    // The kernel takes J by columns dv/dx_j.
    pvk::vec3 c0(M[0], M[3], M[6]), c1(M[1], M[4], M[7]), c2(M[2], M[5], M[8]);
    float swirl = 0;
    pvk::pv_classify(c0, c1, c2, swirl);
    return swirl;
}

}  // namespace pv
