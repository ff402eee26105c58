// Step selection by time and the Lagrange weights of the time derivative.
#include "core/time_axis.h"

#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/printable.h"

namespace pv {

TimeAxis::TimeAxis(std::vector<double> times, const std::string& what) : times_(std::move(times)) {
    if (times_.empty()) throw Error(what + ": a time series needs at least one step");
    for (std::size_t k = 0; k < times_.size(); ++k) {
        if (!std::isfinite(times_[k])) throw Error(what + ": step " + std::to_string(k) + " has no finite time");
        if (k > 0 && !(times_[k] > times_[k - 1]))
            throw Error(what + ": step " + std::to_string(k) + " is at t = " + formatted("%g", times_[k]) + ", not after step " +
                        std::to_string(k - 1) + " at t = " + formatted("%g", times_[k - 1]));
    }
}

std::size_t TimeAxis::nearest(double t) const {
    const double span = back() - front();
    const double slack = 1e-6 * (span > 0 ? span : std::max(1.0, std::abs(front())));
    if (!std::isfinite(t) || t < front() - slack || t > back() + slack)
        throw Error("--time " + formatted("%g", t) + " lies outside the series' " + rangeText());
    std::size_t best = 0;
    for (std::size_t k = 1; k < times_.size(); ++k)
        if (std::abs(times_[k] - t) < std::abs(times_[best] - t)) best = k;
    return best;
}

std::string TimeAxis::rangeText() const {
    return "t = " + formatted("%g", front()) + " .. " + formatted("%g", back()) + " (" + std::to_string(size()) +
           (size() == 1 ? " step)" : " steps)");
}

TimeStencil timeDerivativeStencil(const TimeAxis& axis, std::size_t k) {
    const std::size_t n = axis.size();
    if (n < 2) throw Error("the time derivative needs at least 2 steps; this series has 1");
    if (k >= n) throw Error("internal: step " + std::to_string(k) + " of " + std::to_string(n));
    const std::vector<double>& t = axis.times();
    TimeStencil s;
    if (n == 2) {
        const double h = t[1] - t[0];
        s.count = 2;
        s.step[0] = 0, s.step[1] = 1;
        s.weight[0] = -1 / h, s.weight[1] = 1 / h;
        return s;
    }
    // The three steps nearest k (k in the middle but at the ends), and the derivative of their Lagrange polynomial
    // at t[k]: l_a'(t) = sum over b != a of prod over c != a, b of (t - t_c), over prod over b != a of (t_a - t_b).
    const std::size_t first = k == 0 ? 0 : (k + 1 == n ? n - 3 : k - 1);
    s.count = 3;
    for (int a = 0; a < 3; ++a) s.step[a] = first + std::size_t(a);
    const double x = t[k];
    for (int a = 0; a < 3; ++a) {
        const double ta = t[s.step[a]];
        double num = 0, den = 1;
        for (int b = 0; b < 3; ++b) {
            if (b == a) continue;
            den *= ta - t[s.step[b]];
            double prod = 1;
            for (int c = 0; c < 3; ++c)
                if (c != a && c != b) prod *= x - t[s.step[c]];
            num += prod;
        }
        s.weight[a] = num / den;
    }
    return s;
}

}  // namespace pv
