// A steady vortex seen by a turning and drifting observer: an unsteady flow whose objective cores are known exactly
// (the vortex's own axis, turned and moved with the observer), for the objective-observer tests.
#pragma once
#include <cmath>

#include "core/grid.h"

namespace pvtest {

struct TurningVortex {
    // The observer turns about `spin` (an axis through the origin) at `omega` and drifts by d(t) = drift t + bend t².
    double omega = 0.6;
    pv::Vec3d spin{0, 0, 1};
    pv::Vec3d drift{0.3, 0.15, 0}, bend{0, 0.1, 0.05};
    // The lab's steady vortex: axis through p0 along a, swirl exp(−r²/δ²) about it, axial flow s + α ζ with the
    // matching radial inflow, and an in-plane strain ε that leaves no rotational symmetry (so the optimal observer is
    // unique), yet keeps the axis a line of v ∥ Jv.
    pv::Vec3d p0{0.1, -0.05, 0}, axis{0.25, 0.15, 1};
    double swirl = 2, delta = 0.45, s = 1, alpha = 0.4, eps = 0.3;

    static pv::Vec3d add(const pv::Vec3d& a, const pv::Vec3d& b, double k = 1) {
        return {a[0] + k * b[0], a[1] + k * b[1], a[2] + k * b[2]};
    }
    static double dot(const pv::Vec3d& a, const pv::Vec3d& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
    static pv::Vec3d cross(const pv::Vec3d& a, const pv::Vec3d& b) {
        return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    }
    static pv::Vec3d unit(const pv::Vec3d& a) {
        const double n = std::sqrt(dot(a, a));
        return {a[0] / n, a[1] / n, a[2] / n};
    }
    // R(t) (sign 1) and its transpose (sign −1): the turn by omega t about spin (Rodrigues' formula).
    pv::Vec3d turn(const pv::Vec3d& y, double t, double sign = 1) const {
        const pv::Vec3d n = unit(spin);
        const double c = std::cos(omega * t), sn = sign * std::sin(omega * t);
        const pv::Vec3d nxy = cross(n, y);
        return add(add(add({0, 0, 0}, y, c), nxy, sn), n, dot(n, y) * (1 - c));
    }
    pv::Vec3d displacement(double t) const { return add(add({0, 0, 0}, drift, t), bend, t * t); }
    pv::Vec3d displacementRate(double t) const { return add(drift, bend, 2 * t); }

    pv::Vec3d lab(const pv::Vec3d& x) const {
        const pv::Vec3d a = unit(axis);
        const pv::Vec3d e1 = unit(cross(a, {1, 0, 0})), e2 = cross(a, e1);
        const pv::Vec3d q = add(x, p0, -1);
        const double zeta = dot(q, a);
        const pv::Vec3d r = add(q, a, -zeta);
        const double g = swirl * std::exp(-dot(r, r) / (delta * delta));
        pv::Vec3d v = add(add({0, 0, 0}, cross(a, r), g), a, s + alpha * zeta);
        v = add(v, r, -alpha / 2);
        v = add(add(v, e1, eps * dot(r, e1)), e2, -eps * dot(r, e2));
        return v;
    }
    // The velocity the observer measures at its coordinates y: x = d(t) + R(t) y, so ẏ = Rᵀ(v0(x) − ḋ) − ω n × y.
    pv::Vec3d observed(const pv::Vec3d& y, double t) const {
        const pv::Vec3d x = add(displacement(t), turn(y, t));
        const pv::Vec3d v = turn(add(lab(x), displacementRate(t), -1), t, -1);
        return add(v, cross(unit(spin), y), -omega);
    }
    // Where the observer sees the vortex axis at time t: a point on it and its direction.
    pv::Vec3d axisPoint(double t) const { return turn(add(p0, displacement(t), -1), t, -1); }
    pv::Vec3d axisDirection(double t) const { return turn(unit(axis), t, -1); }

    pv::Lattice lattice(const pv::Dims& dims) const {
        pv::Lattice L;
        L.dims = dims;
        L.origin = {-1, -1, -1};
        for (int a = 0; a < 3; ++a) L.spacing[std::size_t(a)] = 2.0 / (dims[std::size_t(a)] - 1);
        return L;
    }
    template <class F>
    pv::Grid fill(const pv::Dims& dims, F f) const {
        pv::Grid g(lattice(dims), 3);
        for (int k = 0; k < dims[2]; ++k)
            for (int j = 0; j < dims[1]; ++j)
                for (int i = 0; i < dims[0]; ++i) {
                    const pv::Vec3d v = f(g.lattice.world(i, j, k));
                    for (int c = 0; c < 3; ++c) g.at(i, j, k)[c] = float(v[std::size_t(c)]);
                }
        return g;
    }
    pv::Grid sample(double t, const pv::Dims& dims) const {
        return fill(dims, [&](const pv::Vec3d& y) { return observed(y, t); });
    }
    // ∂v/∂t by a central difference in double, far below float32's resolution of v.
    pv::Grid sampleRate(double t, const pv::Dims& dims) const {
        const double h = 1e-4;
        return fill(dims, [&](const pv::Vec3d& y) {
            const pv::Vec3d d = add(observed(y, t + h), observed(y, t - h), -1.0);
            return pv::Vec3d{d[0] / (2 * h), d[1] / (2 * h), d[2] / (2 * h)};
        });
    }
};

}  // namespace pvtest
