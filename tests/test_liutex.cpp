// Liutex: rigid rotation's R is its vorticity, shear has none, scaling v scales R, and the core lines of a Burgers
// vortex (R ∥ ∇|R|) are its axis.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "core/extract.h"
#include "core/fields.h"
#include "core/liutex.h"
#include "core/mask.h"

namespace {

template <class F>
pv::Grid field(int n, F f) {
    pv::Lattice L;
    L.dims = {n, n, n};
    L.origin = {-1, -1, -1};
    L.spacing = {2.0 / (n - 1), 2.0 / (n - 1), 2.0 / (n - 1)};
    pv::Grid g(L, 3);
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const pv::Vec3d x = L.world(i, j, k), v = f(x[0], x[1], x[2]);
                for (int c = 0; c < 3; ++c) g.at(i, j, k)[c] = float(v[std::size_t(c)]);
            }
    return g;
}

// Burgers vortex about the z axis: swirl Γ/(2πr)(1 − exp(−r²/rc²)), radial inflow −α r, axial stretching 2α z.
pv::Vec3d burgers(double x, double y, double z) {
    const double rc = 0.3, circulation = 2 * M_PI, alpha = 0.1, r2 = x * x + y * y;
    const double vt = r2 > 1e-24 ? circulation / (2 * M_PI) * (1 - std::exp(-r2 / (rc * rc))) / r2 : 0;
    return {-alpha * x - vt * y, -alpha * y + vt * x, 2 * alpha * z};
}

}  // namespace

TEST_CASE("Liutex: a rigid rotation's R is its vorticity and a shear's is zero, at any scale", "[liutex]") {
    for (double c : {1e-20, 1.0, 1e20}) {
        const pv::Grid rot = field(12, [&](double x, double y, double z) { return pv::Vec3d{-0.7 * c * y, 0.7 * c * x, 0.3 * c}; });
        const pv::Grid R = pv::liutexVector(pv::jacobian(rot));
        for (std::size_t i = 0; i < R.data.size() / 3; ++i) {
            CHECK(R.data[3 * i] == Approx(0).margin(1e-5 * c));
            CHECK(R.data[3 * i + 1] == Approx(0).margin(1e-5 * c));
            CHECK(R.data[3 * i + 2] == Approx(1.4 * c).epsilon(1e-5));
        }
        const pv::Grid shear = field(12, [&](double x, double y, double z) { return pv::Vec3d{c * y, 0, 0}; });
        const pv::Grid S = pv::liutexVector(pv::jacobian(shear));
        CHECK(*std::max_element(S.data.begin(), S.data.end(), [](float a, float b) { return std::abs(a) < std::abs(b); }) == 0);
    }
}

TEST_CASE("Liutex core lines of a Burgers vortex are its axis", "[liutex]") {
    const int n = 40;
    const pv::Grid v = field(n, burgers);
    const pv::LiutexPair p = pv::liutexPair(v);
    const pv::FieldSet fs = pv::deriveFields(p.R, pv::WChoice::parse("w"), &p.gradMagnitude);
    const pv::ExtractResult r = pv::extractLines(fs, pv::computeFaceFlags(fs));
    const double voxel = v.lattice.spacing[0];
    std::vector<double> d;
    for (const auto& l : r.lines)
        for (const auto& x : l.points) {
            const double e = std::hypot(x[0], x[1]) / voxel;
            if (e < 3) d.push_back(e);
        }
    std::sort(d.begin(), d.end());
    INFO(d.size() << " points near the axis, p95 " << (d.empty() ? -1 : d[std::size_t(0.95 * double(d.size()))]));
    REQUIRE(d.size() > 30);  // the axis crosses 39 cell layers
    CHECK(d[std::size_t(0.95 * double(d.size()))] <= 0.1);
}
