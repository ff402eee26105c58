// Shared test helpers: exact PV lines of the analytic fields and distances to them in voxel units.
#pragma once
#include <cmath>
#include <vector>

#include "core/fields.h"
#include "core/generators.h"

namespace pvtest {

const double kPi = 3.14159265358979323846;

// A straight line through `p` along `d`, in world coordinates.
struct Line {
    pv::Vec3d p, d;
    int cls;  // 1 = vortex coreline, 0 = bifurcation line
};

// Perpendicular distance from x to the line, measured in voxels: each axis divided by its spacing first.
inline double voxelDistance(const pv::Lattice& L, const pv::Vec3d& x, const Line& l) {
    double m[3], d[3];
    for (int a = 0; a < 3; ++a) {
        m[a] = (x[a] - l.p[a]) / L.spacing[a];
        d[a] = l.d[a] / L.spacing[a];
    }
    double c[3] = {m[1] * d[2] - m[2] * d[1], m[2] * d[0] - m[0] * d[2], m[0] * d[1] - m[1] * d[0]};
    return std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]) / std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

// Stuart in (x, y, t): cores at y = 0, x - t = 0 and -2pi; the saddle line at x - t = -pi (inside the domain).
inline std::vector<Line> stuartLines() {
    return {{{0, 0, 0}, {1, 0, 1}, 1}, {{-2 * kPi, 0, 0}, {1, 0, 1}, 1}, {{-kPi, 0, 0}, {1, 0, 1}, 0}};
}

// How far a small Stuart lattice's points may lie from the exact lines, in voxels: the worst sits in the lattice's
// corner cells, where the one-sided differences and the cubic reconstruction's extrapolated border nodes put it
// 0.0102 voxel off at 40 x 24 x 36 (trilinear 0.0091, the median point 0.0035); tests/test_python_common.py has it too.
constexpr double kStuartMaxVoxels = 0.0125;

// Moving center: x = 3/2 - t/2, y = t/2 - 1/2, a vortex coreline.
inline std::vector<Line> movingCenterLines() { return {{{1.5, -0.5, 0}, {-0.5, 0.5, 1}, 1}}; }

// The nearest exact line to x and the distance to it.
inline double nearestLine(const pv::Lattice& L, const pv::Vec3d& x, const std::vector<Line>& lines, int* which = nullptr) {
    double best = 1e300;
    for (std::size_t i = 0; i < lines.size(); ++i) {
        double d = voxelDistance(L, x, lines[i]);
        if (d < best) {
            best = d;
            if (which) *which = int(i);
        }
    }
    return best;
}

}  // namespace pvtest
