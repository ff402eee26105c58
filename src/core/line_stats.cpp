// Coreline roughness: a running quadratic fit in arc length per point, the perpendicular residual in cells.
#include "core/line_stats.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace pv {

bool isCoreline(const PolyLine& l) {
    std::size_t cores = 0;
    for (int c : l.cls) cores += c == 1;
    return 2 * cores > l.cls.size();
}

LineMeasure measureLine(const PolyLine& l) {
    LineMeasure m;
    const std::size_t n = l.points.size();
    if (n == 1) m.coreShare = l.cls[0] == 1 ? 1 : 0;
    double core = 0;
    for (std::size_t i = 0; n > 1 && i + 1 < n + (l.closed ? 1 : 0); ++i) {
        const std::size_t j = (i + 1) % n;
        const double d = std::hypot(l.points[j][0] - l.points[i][0], l.points[j][1] - l.points[i][1],
                                    l.points[j][2] - l.points[i][2]);
        m.length += d;
        core += 0.5 * d * ((l.cls[i] == 1) + (l.cls[j] == 1));
    }
    if (m.length > 0) m.coreShare = core / m.length;
    else if (n > 1) m.coreShare = isCoreline(l) ? 1 : 0;  // all points coincide
    return m;
}

std::string lineSummary(const std::vector<PolyLine>& lines) {
    std::size_t polylines = 0, cores = 0, points = 0;
    for (const PolyLine& l : lines) {
        if (l.points.size() == 1) {
            ++points;
            continue;
        }
        ++polylines;
        cores += isCoreline(l);
    }
    return std::to_string(polylines) + " lines (" + std::to_string(cores) + " vortex corelines, " +
           std::to_string(polylines - cores) + " bifurcation lines) and " + std::to_string(points) + " isolated points";
}

namespace {

// Least-squares x(s) ~ a + b s + c s^2 over the samples (s, x); returns a and b, false when singular.
bool quadraticFit(const std::vector<double>& s, const std::vector<Vec3d>& x, std::size_t lo, std::size_t hi, double s0,
                  Vec3d& a, Vec3d& b) {
    double m[5] = {0, 0, 0, 0, 0};  // sums of s^0 .. s^4
    Vec3d r0{0, 0, 0}, r1{0, 0, 0}, r2{0, 0, 0};
    for (std::size_t j = lo; j <= hi; ++j) {
        const double t = s[j] - s0, t2 = t * t;
        m[0] += 1; m[1] += t; m[2] += t2; m[3] += t2 * t; m[4] += t2 * t2;
        for (int k = 0; k < 3; ++k) { r0[k] += x[j][k]; r1[k] += t * x[j][k]; r2[k] += t2 * x[j][k]; }
    }
    // The normal equations [m0 m1 m2; m1 m2 m3; m2 m3 m4] (a, b, c) = (r0, r1, r2), by Cramer's rule.
    auto det3 = [](double a11, double a12, double a13, double a21, double a22, double a23, double a31, double a32,
                   double a33) {
        return a11 * (a22 * a33 - a23 * a32) - a12 * (a21 * a33 - a23 * a31) + a13 * (a21 * a32 - a22 * a31);
    };
    const double d = det3(m[0], m[1], m[2], m[1], m[2], m[3], m[2], m[3], m[4]);
    if (!(std::abs(d) > 1e-12 * m[0] * m[2] * m[4])) return false;
    for (int k = 0; k < 3; ++k) {
        a[k] = det3(r0[k], m[1], m[2], r1[k], m[2], m[3], r2[k], m[3], m[4]) / d;
        b[k] = det3(m[0], r0[k], m[2], m[1], r1[k], m[3], m[2], r2[k], m[4]) / d;
    }
    return true;
}

}  // namespace

CorelineRoughness corelineRoughness(const std::vector<PolyLine>& lines, const Lattice& L, double windowVoxels, Vec3d lo,
                                    Vec3d hi) {
    const double hmin = std::min({L.spacing[0], L.spacing[1], L.spacing[2]});
    const double half = 0.5 * windowVoxels * std::max({L.spacing[0], L.spacing[1], L.spacing[2]});
    const Vec3d top = L.upper();
    for (int k = 0; k < 3; ++k) {
        lo[k] = std::max(lo[k], L.origin[k] + half);
        hi[k] = std::min(hi[k], top[k] - half);
    }
    auto inside = [&](const Vec3d& p) {
        return p[0] >= lo[0] && p[0] <= hi[0] && p[1] >= lo[1] && p[1] <= hi[1] && p[2] >= lo[2] && p[2] <= hi[2];
    };
    CorelineRoughness out;
    double sum = 0;
    for (const PolyLine& l : lines) {
        if (!isCoreline(l) || l.points.size() < 3) continue;
        std::vector<double> s(l.points.size(), 0.0);
        for (std::size_t i = 1; i < s.size(); ++i) {
            double d = 0;
            for (int k = 0; k < 3; ++k) d += (l.points[i][k] - l.points[i - 1][k]) * (l.points[i][k] - l.points[i - 1][k]);
            s[i] = s[i - 1] + std::sqrt(d);
        }
        if (s.back() < 8 * half) continue;
        ++out.lines;
        std::size_t first = 0, last = 0;  // the window's points
        for (std::size_t i = 0; i < s.size(); ++i) {
            if (s[i] < half || s[i] > s.back() - half || !inside(l.points[i])) continue;
            while (s[first] < s[i] - half) ++first;
            while (last + 1 < s.size() && s[last + 1] <= s[i] + half) ++last;
            Vec3d a, b;
            if (last < first + 3 || !quadraticFit(s, l.points, first, last, s[i], a, b)) continue;
            const double bn = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
            if (!(bn > 0)) continue;
            Vec3d e;
            double along = 0;
            for (int k = 0; k < 3; ++k) {
                e[k] = l.points[i][k] - a[k];
                along += e[k] * b[k] / bn;
            }
            const double d2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2] - along * along;
            sum += std::max(d2, 0.0) / (hmin * hmin);
            ++out.points;
        }
    }
    out.rmsCells = out.points ? std::sqrt(sum / double(out.points)) : 0.0;
    return out;
}

}  // namespace pv
