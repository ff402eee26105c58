// How far explicit lines lie from the exact lines of the analytic fields, in voxels: shared by the benches.
#pragma once
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "container/extract_lines.h"
#include "core/error.h"
#include "core/fields.h"
#include "core/generators.h"

namespace pvbench {

// A straight exact line p + s d.
struct ExactLine {
    pv::Vec3d p, d;
};

// DESIGN.md section 3: the Stuart vortex's two cores and saddle line, the moving center's line; the Burgers axis.
// They are the lines of w = a and of w = b alike (w = b has further lines besides them on Stuart).
inline std::vector<ExactLine> exactLinesOf(const std::string& name) {
    const double pi = 3.14159265358979323846;
    if (name == "stuart") return {{{0, 0, 0}, {1, 0, 1}}, {{-2 * pi, 0, 0}, {1, 0, 1}}, {{-pi, 0, 0}, {1, 0, 1}}};
    if (name == "moving-center") return {{{1.5, -0.5, 0}, {-0.5, 0.5, 1}}};
    if (name == "burgers") return {{{0, 0, 0}, {0, 0, 1}}};
    throw pv::Error("no exact lines known for '" + name + "'");
}

// A point's distance to the nearest of the lines in voxels (each axis in its own spacing, as the tests measure it).
inline double voxelDistance(const pv::Vec3d& x, const std::vector<ExactLine>& lines, const pv::Lattice& L) {
    double best = 1e300;
    for (const ExactLine& l : lines) {
        double q[3], d[3];
        for (int a = 0; a < 3; ++a) {
            q[a] = (x[a] - l.p[a]) / L.spacing[a];
            d[a] = l.d[a] / L.spacing[a];
        }
        const double dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        const double t = (q[0] * d[0] + q[1] * d[1] + q[2] * d[2]) / dd;
        double r2 = 0;
        for (int a = 0; a < 3; ++a) r2 += (q[a] - t * d[a]) * (q[a] - t * d[a]);
        best = std::min(best, std::sqrt(r2));
    }
    return best;
}

namespace detail {
// d/ds g(x + s u) at s = 0 by the fourth-order central difference with step h, in double.
template <class G>
pv::Vec3d directional(const G& g, const pv::Vec3d& x, const pv::Vec3d& u, double h) {
    auto at = [&](double s) { return g(pv::Vec3d{x[0] + s * u[0], x[1] + s * u[1], x[2] + s * u[2]}); };
    const pv::Vec3d m2 = at(-2 * h), m1 = at(-h), p1 = at(h), p2 = at(2 * h);
    pv::Vec3d r;
    for (int c = 0; c < 3; ++c) r[c] = (m2[c] - 8 * m1[c] + 8 * p1[c] - p2[c]) / (12 * h);
    return r;
}
}  // namespace detail

// b = (grad a) v, a = J v, of a generator's closed-form v at the lattice's nodes, rounded once to float32: nested
// directional differences in double with steps 1e-3 and 1e-2 (truncation about 1e-8 of b's scale on fields of
// unit length scale, such as Stuart's), the w = b a derivation from the float32 samples can at best approach.
inline pv::Grid exactJerk(const std::string& name, const pv::Lattice& L) {
    auto v = [&](const pv::Vec3d& x) { return pv::evaluate(name, x); };
    auto a = [&](const pv::Vec3d& x) { return detail::directional(v, x, v(x), 1e-3); };
    pv::Grid g(L, 3);
    for (int k = 0; k < L.dims[2]; ++k)
        for (int j = 0; j < L.dims[1]; ++j)
            for (int i = 0; i < L.dims[0]; ++i) {
                const pv::Vec3d x = L.world(i, j, k);
                const pv::Vec3d b = detail::directional(a, x, v(x), 1e-2);
                for (int c = 0; c < 3; ++c) g.at(i, j, k)[c] = float(b[c]);
            }
    return g;
}

inline double quantile(std::vector<double> v, double q) {
    if (v.empty()) return NAN;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, std::size_t(q * double(v.size())))];
}

struct LineAccuracy {
    std::size_t onExact = 0, elsewhere = 0;  // points within half a voxel of an exact line, and the others
    double p50 = NAN, p95 = NAN, max = NAN;  // of the former, in voxels
    double seconds = 0;                      // the extraction's
};

// The explicit lines of `fs` (the default strength criterion) against the exact lines: the distances of the points
// within half a voxel of one (w = b has more PV lines than the listed ones; those are counted apart).
inline LineAccuracy lineAccuracy(const pv::FieldSet& fs, const std::vector<ExactLine>& exact, bool cubic) {
    pv::LineOptions o;
    o.cubic = cubic;
    const auto t0 = std::chrono::steady_clock::now();
    const pv::ExtractResult r = pv::extractFieldLines(fs, o);
    LineAccuracy a;
    a.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::vector<double> d;
    for (const pv::PolyLine& l : r.lines)
        for (const pv::Vec3d& p : l.points) {
            const double x = voxelDistance(p, exact, fs.v.lattice);
            if (x < 0.5) d.push_back(x);
            else ++a.elsewhere;
        }
    a.onExact = d.size();
    a.p50 = quantile(d, 0.5);
    a.p95 = quantile(d, 0.95);
    a.max = quantile(d, 1.0);
    return a;
}

}  // namespace pvbench
