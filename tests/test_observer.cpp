// Objective cores: the box-summed optimal observer equals direct summation, a steady flow needs no observer, and a
// steady vortex seen by a turning (and translating) observer gives its own axis back where v ∥ a and v ∥ Da do not.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <random>

#include "core/extract.h"
#include "core/fields.h"
#include "core/mask.h"
#include "core/observer.h"
#include "observer_fields.h"

namespace {

using pvtest::TurningVortex;

// Distances, in voxels, of the points of the lines that come within `near` voxels of the exact axis; their p95.
double p95Near(const pv::ExtractResult& r, const pv::Vec3d& p, const pv::Vec3d& a, double voxel, double near,
               std::size_t& count) {
    std::vector<double> d;
    for (const auto& l : r.lines)
        for (const auto& x : l.points) {
            const pv::Vec3d q{x[0] - p[0], x[1] - p[1], x[2] - p[2]};
            const double t = q[0] * a[0] + q[1] * a[1] + q[2] * a[2];
            const double e = std::sqrt(std::pow(q[0] - t * a[0], 2) + std::pow(q[1] - t * a[1], 2) +
                                       std::pow(q[2] - t * a[2], 2)) / voxel;
            if (e < near) d.push_back(e);
        }
    count = d.size();
    if (d.empty()) return INFINITY;
    std::sort(d.begin(), d.end());
    return d[std::min(d.size() - 1, std::size_t(0.95 * double(d.size())))];
}

pv::ExtractResult linesOf(const pv::Grid& v, const pv::Grid& w) {
    const pv::FieldSet fs = pv::deriveFields(v, pv::WChoice::parse("w"), &w);
    return pv::extractLines(fs, pv::computeFaceFlags(fs));
}

}  // namespace

TEST_CASE("the normal equations assembled from product sums equal the direct sums of MᵀM", "[observer]") {
    const TurningVortex f;
    const pv::Grid v = f.sample(0.3, {14, 12, 11}), vt = f.sampleRate(0.3, {14, 12, 11});
    const pv::Grid J = pv::jacobian(v);
    for (int radius : {1, 3})
        for (const auto& n : {std::array<int, 3>{0, 0, 0}, {6, 5, 4}, {13, 11, 10}}) {
            double A[144], b[12], A2[144], b2[12];
            pv::observerNormalEquations(v, J, vt, radius, n[0], n[1], n[2], A, b);
            pv::observerNormalEquationsFromChannels(v, J, vt, radius, n[0], n[1], n[2], A2, b2);
            double scale = 0;
            for (double x : A) scale = std::max(scale, std::abs(x));
            for (int q = 0; q < 144; ++q) {
                INFO("radius " << radius << " entry " << q / 12 << " " << q % 12);
                CHECK(A2[q] == Approx(A[q]).margin(1e-9 * scale));
            }
            for (int q = 0; q < 12; ++q) {
                INFO("b " << q);
                CHECK(b2[q] == Approx(b[q]).margin(1e-9 * scale));
            }
        }
}

TEST_CASE("the running box sums give every node the normal equations of its own neighbourhood", "[observer]") {
    const TurningVortex f;
    const pv::Grid v = f.sample(0.3, {14, 12, 11}), vt = f.sampleRate(0.3, {14, 12, 11});
    const pv::Grid J = pv::jacobian(v);
    for (int radius : {1, 2, 4}) {
        std::size_t visited = 0, bad = 0;
        std::mutex m;
        pv::forEachObserverSystem(v, vt, radius, J, [&](int i, int j, int k, const double* A, const double* b) {
            double Ad[144], bd[12];
            pv::observerNormalEquations(v, J, vt, radius, i, j, k, Ad, bd);
            double scale = 0;
            for (double x : Ad) scale = std::max(scale, std::abs(x));
            std::size_t wrong = 0;
            for (int q = 0; q < 144; ++q) wrong += std::abs(A[q] - Ad[q]) > 1e-9 * scale;
            for (int q = 0; q < 12; ++q) wrong += std::abs(b[q] - bd[q]) > 1e-9 * scale;
            std::lock_guard<std::mutex> lock(m);
            ++visited;
            bad += wrong;
        });
        INFO("radius " << radius);
        CHECK(visited == v.lattice.nodeCount());
        CHECK(bad == 0);
    }
}

TEST_CASE("a steady flow needs no observer: the observed flow is v and its w is the acceleration", "[observer]") {
    TurningVortex f;
    f.omega = 0, f.drift = f.bend = {0, 0, 0};  // the lab frame: steady
    const pv::Grid v = f.sample(0, {20, 20, 20}), vt = f.sampleRate(0, {20, 20, 20});
    const pv::ObservedFlow o = pv::observeOptimal(v, vt, 2);
    const pv::Grid a = pv::multiply(pv::jacobian(v), v);
    double worst = 0, scale = 0;
    for (std::size_t i = 0; i < v.data.size(); ++i) {
        worst = std::max({worst, double(std::abs(o.v.data[i] - v.data[i])), double(std::abs(o.w.data[i] - a.data[i]))});
        scale = std::max(scale, double(std::abs(a.data[i])));
    }
    CHECK(worst <= 1e-5 * scale);
}

TEST_CASE("a vortex seen by a turning, drifting observer gives its own axis back, objectively", "[observer]") {
    const TurningVortex f;
    const pv::Dims dims{40, 40, 40};
    for (double t : {0.0, 0.8}) {
        const pv::Grid v = f.sample(t, dims), vt = f.sampleRate(t, dims);
        const double voxel = v.lattice.spacing[0];
        const pv::Vec3d p = f.axisPoint(t), a = f.axisDirection(t);
        const pv::ObservedFlow o = pv::observeOptimal(v, vt, 2);
        std::size_t n = 0;
        const double objective = p95Near(linesOf(o.v, o.w), p, a, voxel, 3, n);
        INFO("t = " << t << ": objective cores p95 " << objective << " voxel over " << n << " points");
        CHECK(n > 40);
        CHECK(objective <= 0.1);
        // The observer-dependent cores of the same flow: v ∥ Jv and v ∥ v_t + Jv are off the axis.
        const pv::Grid Jv = pv::multiply(pv::jacobian(v), v);
        pv::Grid Da = Jv;
        for (std::size_t i = 0; i < Da.data.size(); ++i) Da.data[i] += vt.data[i];
        std::size_t na = 0, nd = 0;
        const double plain = p95Near(linesOf(v, Jv), p, a, voxel, 3, na);
        const double material = p95Near(linesOf(v, Da), p, a, voxel, 3, nd);
        INFO("v || a: p95 " << plain << " over " << na << "; v || Da: p95 " << material << " over " << nd);
        CHECK((plain > 0.5 || na < n / 2));
        CHECK((material > 0.5 || nd < n / 2));
    }
}

TEST_CASE("objective cores do not depend on the observer: random rigid motions give the same lab axis", "[observer]") {
    std::mt19937 rng(20261218);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int trial = 0; trial < 4; ++trial) {
        TurningVortex f;
        f.spin = {u(rng), u(rng), u(rng)};
        f.omega = 0.8 * u(rng);
        f.drift = {0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng)};
        f.bend = {0.1 * u(rng), 0.1 * u(rng), 0.1 * u(rng)};
        const double t = 0.5 + 0.5 * u(rng);
        const pv::Grid v = f.sample(t, {32, 32, 32}), vt = f.sampleRate(t, {32, 32, 32});
        const pv::ObservedFlow o = pv::observeOptimal(v, vt, 2);
        std::size_t n = 0;
        const double p95 = p95Near(linesOf(o.v, o.w), f.axisPoint(t), f.axisDirection(t), v.lattice.spacing[0], 3, n);
        INFO("trial " << trial << " (seed 20261218): p95 " << p95 << " voxel over " << n << " points");
        CHECK(n > 30);
        CHECK(p95 <= 0.1);  // the stated tolerance: a tenth of a voxel, as for the turning observer
    }
}
