// The stored times of a time series, how a front end's time picks a step, and the time-derivative stencils.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace pv {

// Strictly increasing finite times, one per stored step (a series container's, or a list of frames').
class TimeAxis {
public:
    TimeAxis() = default;
    // Throws pv::Error naming `what` (a file) unless the times are finite and strictly increasing, and at least one.
    TimeAxis(std::vector<double> times, const std::string& what);

    const std::vector<double>& times() const { return times_; }
    std::size_t size() const { return times_.size(); }
    double front() const { return times_.front(); }
    double back() const { return times_.back(); }

    // The step stored nearest to t (the earlier one of two equally near). A time outside [front, back], beyond
    // rounding (a millionth of the span), is an error naming the range: a later time would silently show the last
    // step as if the flow had stopped.
    std::size_t nearest(double t) const;
    // "t = 0 .. 10 (41 steps)"
    std::string rangeText() const;

private:
    std::vector<double> times_;
};

// d/dt at a step from its neighbours: second-order central differences (Lagrange weights, so uneven steps are
// exact for quadratics too), one-sided second order at the ends, first order when the series has two steps.
struct TimeStencil {
    std::size_t step[3] = {0, 0, 0};
    double weight[3] = {0, 0, 0};
    int count = 0;
};
// Throws pv::Error when the axis has a single step (there is no time derivative to take).
TimeStencil timeDerivativeStencil(const TimeAxis& axis, std::size_t k);

}  // namespace pv
