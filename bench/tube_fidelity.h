// How faithfully rendered tubes follow given lines: per pixel, how far the pixel's ray passes from the lines.
//
// A tube of radius r about a line covers exactly the pixels whose ray (inside the domain) passes within r of the
// line. So with a tolerance band of `band` world units: a rendered tube pixel whose ray passes farther than r + band
// from every line is drawn outside the tube (a shard), and a pixel whose ray passes within r - band of a line but is
// not drawn is a hole. The lines are the exact ones on analytic fields, or extracted polylines as a reference where
// no closed form exists. Shared by tests/test_tube_fidelity.cpp and pvcast-bench-tubes.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "core/grid.h"
#include "core/kernel.h"

namespace pvbench {

// A polyline in world coordinates; a straight exact line is given by two points spanning the domain.
struct RefLine {
    std::vector<pv::Vec3d> points;
    bool closed = false;
};

struct TubeFidelity {
    std::size_t area = 0;      // pixels whose ray passes within r of a line: the exact tubes' image
    std::size_t drawn = 0;     // pixels drawn as tube
    std::size_t outside = 0;   // drawn, though the ray passes farther than r + band from every line
    std::size_t holes = 0;     // not drawn, though the ray passes within r - band of a line
    double outsideFraction() const { return area ? double(outside) / double(area) : 0.0; }
    double holeFraction() const { return area ? double(holes) / double(area) : 0.0; }
};

namespace fidelity {

inline double dot3(const pv::Vec3d& a, const pv::Vec3d& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline pv::Vec3d sub3(const pv::Vec3d& a, const pv::Vec3d& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline pv::Vec3d axpy(const pv::Vec3d& a, const pv::Vec3d& d, double t) { return {a[0] + t * d[0], a[1] + t * d[1], a[2] + t * d[2]}; }

// Distance between segments p0 + s (p1 - p0) and q0 + t (q1 - q0), s, t in [0, 1] (Ericson, Real-Time Collision
// Detection, 5.1.9).
inline double segmentDistance(const pv::Vec3d& p0, const pv::Vec3d& p1, const pv::Vec3d& q0, const pv::Vec3d& q1) {
    const pv::Vec3d d1 = sub3(p1, p0), d2 = sub3(q1, q0), r = sub3(p0, q0);
    const double a = dot3(d1, d1), e = dot3(d2, d2), f = dot3(d2, r);
    double s = 0, t = 0;
    if (a <= 1e-300 && e <= 1e-300) return std::sqrt(dot3(r, r));
    if (a <= 1e-300) {
        t = std::clamp(f / e, 0.0, 1.0);
    } else {
        const double c = dot3(d1, r);
        if (e <= 1e-300) {
            s = std::clamp(-c / a, 0.0, 1.0);
        } else {
            const double b = dot3(d1, d2), den = a * e - b * b;
            s = den > 1e-300 ? std::clamp((b * f - c * e) / den, 0.0, 1.0) : 0.0;
            t = (b * s + f) / e;
            if (t < 0) {
                t = 0;
                s = std::clamp(-c / a, 0.0, 1.0);
            } else if (t > 1) {
                t = 1;
                s = std::clamp((b - c) / a, 0.0, 1.0);
            }
        }
    }
    const pv::Vec3d x = axpy(p0, d1, s), y = axpy(q0, d2, t);
    const pv::Vec3d g = sub3(x, y);
    return std::sqrt(dot3(g, g));
}

// The smallest distance from the ray's span inside the domain to any of the lines; 1e300 when the ray misses it.
inline double rayDistance(const pvk::pv_render_params& p, int x, int y, const std::vector<RefLine>& lines) {
    const pvk::vec3 d = pvk::pv_camera_ray(p, x, y);
    float t0, t1;
    if (!pvk::pv_ray_box(p.cam_pos, d, p.box_lo, p.box_hi, t0, t1)) return 1e300;
    const pv::Vec3d o{p.cam_pos.x, p.cam_pos.y, p.cam_pos.z}, dd{d.x, d.y, d.z};
    const pv::Vec3d a = axpy(o, dd, t0), b = axpy(o, dd, t1);
    double best = 1e300;
    for (const RefLine& l : lines) {
        const std::size_t n = l.points.size();
        if (n == 1) best = std::min(best, segmentDistance(a, b, l.points[0], l.points[0]));
        for (std::size_t i = 0; i + 1 < n; ++i) best = std::min(best, segmentDistance(a, b, l.points[i], l.points[i + 1]));
        if (l.closed && n > 2) best = std::min(best, segmentDistance(a, b, l.points[n - 1], l.points[0]));
    }
    return best;
}

}  // namespace fidelity

// Counts the pixels of an image against the lines: `drawn[i]` says whether pixel i (row 0 at the top) shows a tube.
// The band is in world units (the tests and the bench use 0.15 of p.voxel, the largest spacing).
inline TubeFidelity measureTubes(const pvk::pv_render_params& p, const std::vector<bool>& drawn,
                                 const std::vector<RefLine>& lines, double band) {
    TubeFidelity f;
    const double r = p.radius;
    for (int y = 0; y < p.height; ++y)
        for (int x = 0; x < p.width; ++x) {
            const bool tube = drawn[std::size_t(y) * std::size_t(p.width) + std::size_t(x)];
            const double dist = fidelity::rayDistance(p, x, y, lines);
            f.area += dist <= r;
            f.drawn += tube;
            f.outside += tube && dist > r + band;
            f.holes += !tube && dist < r - band;
        }
    return f;
}

// An infinite straight line p + s d as the segment that spans the domain [lo, hi] (and a little beyond).
inline RefLine straightLine(const pv::Vec3d& p, const pv::Vec3d& d, const pv::Vec3d& lo, const pv::Vec3d& hi) {
    double diag = 0;
    for (int a = 0; a < 3; ++a) diag += (hi[a] - lo[a]) * (hi[a] - lo[a]);
    diag = std::sqrt(diag);
    const double n = std::sqrt(fidelity::dot3(d, d));
    // The point of the line nearest the domain's centre, and a diagonal either way.
    const pv::Vec3d c{0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
    const pv::Vec3d u{d[0] / n, d[1] / n, d[2] / n};
    const pv::Vec3d m = fidelity::axpy(p, u, fidelity::dot3(fidelity::sub3(c, p), u));
    return {{fidelity::axpy(m, u, -2 * diag), fidelity::axpy(m, u, 2 * diag)}, false};
}

}  // namespace pvbench
