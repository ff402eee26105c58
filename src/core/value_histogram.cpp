// Quantiles of the binned values: the bin at which the running count reaches the quantile's rank, interpolated in it.
#include "core/value_histogram.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace pv {

void ValueHistogram::add(const ValueHistogram& o) {
    for (std::size_t i = 0; i < bins_.size(); ++i) bins_[i] += o.bins_[i];
    count_ += o.count_;
}

double ValueHistogram::quantile(double q) const {
    if (count_ == 0) return 0;
    const std::uint64_t rank = std::uint64_t(std::ceil(q * double(count_)));
    std::uint64_t run = 0;
    for (std::size_t i = 0; i < bins_.size(); ++i) {
        run += bins_[i];
        if (run >= rank && run > 0) {
            if (i == 0) return 0;  // the bin of zero (and the smallest subnormals)
            // Linear within the bin, between the smallest and the largest float with these top 16 bits: a quantile
            // at a bin's upper edge jumped by the bin's width (0.8%) when c v moved a few values across an edge,
            // which changed a render of c v; interpolated, it moves by what those few values move it.
            const std::uint32_t lo = std::uint32_t(i) << 16, hi = lo | 0xFFFFu;
            float a, b;
            std::memcpy(&a, &lo, sizeof a);
            std::memcpy(&b, &hi, sizeof b);
            const double f = double(rank - (run - bins_[i])) / double(bins_[i]);
            return double(a) + f * (double(b) - double(a));
        }
    }
    return 0;
}

double ValueHistogram::meanSquareFill(double top) const {
    if (count_ == 0 || !(top > 0)) return 0;
    double sum = 0;
    for (std::size_t i = 0; i < bins_.size(); ++i) {
        if (bins_[i] == 0) continue;
        const std::uint32_t lo = std::uint32_t(i) << 16, hi = lo | 0xFFFFu;
        float a, b;
        std::memcpy(&a, &lo, sizeof a);
        std::memcpy(&b, &hi, sizeof b);
        const double s = std::min(0.5 * (double(a) + double(b)) / top, 1.0);
        sum += double(bins_[i]) * s * s;
    }
    return sum / double(count_);
}

}  // namespace pv
