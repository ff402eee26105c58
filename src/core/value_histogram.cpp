// Quantiles of the binned values: the first bin at which the running count reaches the quantile's rank.
#include "core/value_histogram.h"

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
            // The bin's upper edge: the largest float with these top 16 bits.
            const std::uint32_t b = std::uint32_t(i) << 16 | 0xFFFFu;
            float x;
            std::memcpy(&x, &b, sizeof x);
            return double(x);
        }
    }
    return 0;
}

}  // namespace pv
