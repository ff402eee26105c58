// A streaming histogram of non-negative floats, for the context range: a high percentile instead of the peak.
#pragma once
#include <cstdint>
#include <vector>

namespace pv {

// The context volume's default top: the vorticity magnitude below which this fraction of the fluid nodes lies.
// The peak sits in one vortex core, so a transfer function topping out there leaves the rest of the flow all but
// transparent (README, "Context").
constexpr double kContextQuantile = 0.995;

// The context volume's default opacity makes a ray along the domain's longest axis this optically deep on average
// (e^-1 of the light behind it gets through), whatever share of the domain the vortices fill, so the tornado's few
// cores show and ABC's space-filling ones no longer hide the lines; but never deeper than 1 across kCoreVoxels
// voxels at the transfer function's top, so a line inside a vortex core that wide still shows through it (README,
// "Context").
constexpr double kContextDepth = 1.0;
constexpr double kCoreVoxels = 8.0;

// Values binned by their top 16 bits (sign, exponent and 7 mantissa bits): bins 0.8% wide at any magnitude, so a
// quantile is exact to 0.8% whatever the data's units, and histograms of slabs add up to the whole field's.
class ValueHistogram {
public:
    ValueHistogram() : bins_(std::size_t(1) << 15, 0) {}
    // Non-finite and negative values are not counted.
    void add(float x) {
        if (!(x >= 0.f) || x > 3.4e38f) return;
        std::uint32_t b;
        __builtin_memcpy(&b, &x, sizeof b);
        ++bins_[b >> 16];
        ++count_;
    }
    void add(const ValueHistogram& o);
    std::uint64_t count() const { return count_; }
    // The q-quantile of the values added, interpolated linearly by rank within its bin; 0 when there are none.
    double quantile(double q) const;
    // The mean of min(x / top, 1)^2 over the values added, each taken at its bin's middle: how much of a transfer
    // function whose opacity grows with the square of x / top the data fills (0 when there are none).
    double meanSquareFill(double top) const;

private:
    std::vector<std::uint64_t> bins_;
    std::uint64_t count_ = 0;
};

}  // namespace pv
