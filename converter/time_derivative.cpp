// A reader whose slices are the finite-difference time derivative of a series' neighbouring steps.
#include "converter/time_derivative.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace pv {

namespace {

class TimeDerivativeReader : public VolumeReader {
public:
    TimeDerivativeReader(const TimeStencil& s, const std::function<std::unique_ptr<VolumeReader>(std::size_t)>& open,
                         const std::string& name)
        : stencil_(s) {
        path_ = name;
        // The middle step of even central differences weighs nothing (up to rounding): it is not read.
        double largest = 0;
        for (int a = 0; a < s.count; ++a) largest = std::max(largest, std::abs(s.weight[a]));
        stencil_.count = 0;
        for (int a = 0; a < s.count; ++a)
            if (std::abs(s.weight[a]) > 1e-9 * largest) {
                stencil_.step[stencil_.count] = s.step[a];
                stencil_.weight[stencil_.count++] = s.weight[a];
            }
        for (int a = 0; a < stencil_.count; ++a) {
            const std::size_t k = stencil_.step[a];
            steps_.push_back(open(k));
            const VolumeReader& r = *steps_.back();
            if (r.components() != 3)
                throw Error("step " + std::to_string(k) + " of " + name + " holds " + std::to_string(r.components()) +
                            " components per node; a velocity field needs 3");
            if (a > 0 && !r.lattice().sameAs(steps_[0]->lattice()))
                throw Error("step " + std::to_string(k) + " of " + name + " is not on the lattice of step " +
                            std::to_string(stencil_.step[0]));
        }
        lattice_ = steps_[0]->lattice();
        components_ = 3;
        description_ = "dv/dt of " + name + " from " + std::to_string(stencil_.count) + " steps";
    }

    void readSlices(int k0, int k1, float* out) override {
        checkSliceRange(k0, k1);
        const std::size_t n = std::size_t(k1 - k0) * std::size_t(lattice_.dims[0]) * std::size_t(lattice_.dims[1]) * 3;
        scratch_.resize(n);
        for (int a = 0; a < stencil_.count; ++a) {
            steps_[std::size_t(a)]->readSlices(k0, k1, scratch_.data());
            const float w = float(stencil_.weight[a]);
            if (a == 0)
                for (std::size_t i = 0; i < n; ++i) out[i] = w * scratch_[i];
            else
                for (std::size_t i = 0; i < n; ++i) out[i] += w * scratch_[i];
        }
    }

private:
    TimeStencil stencil_;
    std::vector<std::unique_ptr<VolumeReader>> steps_;
    std::vector<float> scratch_;
};

}  // namespace

std::unique_ptr<VolumeReader> openTimeDerivative(const TimeStencil& stencil,
                                                 const std::function<std::unique_ptr<VolumeReader>(std::size_t)>& open,
                                                 const std::string& name) {
    if (stencil.count < 2) throw Error("internal: a time derivative needs at least 2 steps");
    return std::make_unique<TimeDerivativeReader>(stencil, open, name);
}

}  // namespace pv
