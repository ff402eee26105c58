// Liutex per node: the eigen-analysis of ∇v in double (real root of the characteristic cubic, its eigenvector as
// the best-conditioned cross product of two rows of J − λI) and the magnitude's gradient by the Jacobian's stencils.
#include "core/liutex.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/fields.h"

namespace pv {

namespace {

// R at one node; J row-major. False (R = 0) where the eigenvalues are all real.
void liutexAt(const float* Jf, float* out) {
    out[0] = out[1] = out[2] = 0;
    double m = 0;
    for (int q = 0; q < 9; ++q) m = std::max(m, std::abs(double(Jf[q])));
    if (!(m > 0)) return;
    double J[9];
    for (int q = 0; q < 9; ++q) J[q] = Jf[q] / m;
    const double tr = J[0] + J[4] + J[8];
    const double s2 = (J[0] * J[4] - J[1] * J[3]) + (J[0] * J[8] - J[2] * J[6]) + (J[4] * J[8] - J[5] * J[7]);
    const double det = J[0] * (J[4] * J[8] - J[5] * J[7]) - J[1] * (J[3] * J[8] - J[5] * J[6]) +
                       J[2] * (J[3] * J[7] - J[4] * J[6]);
    const double p = s2 - tr * tr / 3, q = -2 * tr * tr * tr / 27 + tr * s2 / 3 - det;
    const double disc = q * q / 4 + p * p * p / 27;
    if (disc <= 1e-12) return;  // a repeated or three real roots: no rotation (the kernel's margin, in double)
    const double sd = std::sqrt(disc);
    const double u = std::cbrt(-q / 2 + sd), w = std::cbrt(-q / 2 - sd);
    const double lr = u + w + tr / 3, lci = std::sqrt(3.0) / 2 * std::abs(u - w);
    // The real eigenvector: the null direction of J − λ_r I, the largest cross product of two of its rows.
    const double A[9] = {J[0] - lr, J[1], J[2], J[3], J[4] - lr, J[5], J[6], J[7], J[8] - lr};
    double best[3] = {0, 0, 0}, bestNorm = 0;
    for (int a = 0; a < 3; ++a) {
        const int b = (a + 1) % 3;
        const double c[3] = {A[3 * a + 1] * A[3 * b + 2] - A[3 * a + 2] * A[3 * b + 1],
                             A[3 * a + 2] * A[3 * b] - A[3 * a] * A[3 * b + 2],
                             A[3 * a] * A[3 * b + 1] - A[3 * a + 1] * A[3 * b]};
        const double n = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
        if (n > bestNorm) bestNorm = n, best[0] = c[0], best[1] = c[1], best[2] = c[2];
    }
    if (!(bestNorm > 0)) return;
    const double inv = 1 / std::sqrt(bestNorm);
    double r[3] = {best[0] * inv, best[1] * inv, best[2] * inv};
    const double omega[3] = {J[7] - J[5], J[2] - J[6], J[3] - J[1]};
    double wr = omega[0] * r[0] + omega[1] * r[1] + omega[2] * r[2];
    if (wr < 0) wr = -wr, r[0] = -r[0], r[1] = -r[1], r[2] = -r[2];
    const double mag = m * (wr - std::sqrt(std::max(0.0, wr * wr - 4 * lci * lci)));
    for (int c = 0; c < 3; ++c) out[c] = float(mag * r[c]);
}

}  // namespace

Grid liutexVector(const Grid& J) {
    if (J.components != 9) throw Error("the Liutex vector needs a 9-component Jacobian");
    Grid R(J.lattice, 3);
    const std::size_t n = J.lattice.nodeCount();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n), [&](const tbb::blocked_range<std::size_t>& rg) {
        for (std::size_t i = rg.begin(); i != rg.end(); ++i) liutexAt(J.data.data() + 9 * i, R.data.data() + 3 * i);
    });
    return R;
}

LiutexPair liutexPair(const Grid& v) {
    LiutexPair p;
    p.R = liutexVector(jacobian(v));
    // |R| as the first component of a vector field, so the Jacobian's stencils give its gradient as the first row.
    Grid mag(v.lattice, 3);
    const std::size_t n = v.lattice.nodeCount();
    for (std::size_t i = 0; i < n; ++i) {
        const float* r = p.R.data.data() + 3 * i;
        mag.data[3 * i] = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    }
    const Grid G = jacobian(mag);
    p.gradMagnitude = Grid(v.lattice, 3);
    for (std::size_t i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) p.gradMagnitude.data[3 * i + c] = G.data[9 * i + c];
    for (std::size_t i = 0; i < n; ++i)
        if (mag.data[3 * i] == 0)
            for (int c = 0; c < 3; ++c)
                p.R.data[3 * i + c] = p.gradMagnitude.data[3 * i + c] = std::numeric_limits<float>::quiet_NaN();
    return p;
}

}  // namespace pv
