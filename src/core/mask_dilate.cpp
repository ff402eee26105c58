// dilateBox: the mask's separable box dilation, one sliding-window count per axis instead of a scan per cell.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/mask.h"
#include "core/thread_scratch.h"

namespace pv {

namespace {

// Rows of `len` bytes at in + q * stride for q in [0, count): out row q = OR of in rows [q - d, q + d] clipped to
// the range, as 0/1. Counts of the set bytes in the window slide along q, so each row costs O(len) whatever d is,
// and the inner loops run over contiguous bytes.
void dilateRows(const std::uint8_t* in, std::uint8_t* out, std::size_t stride, int count, int len, int d,
                std::vector<std::uint32_t>& sum) {
    sum.assign(std::size_t(len), 0);
    auto add = [&](int q, std::uint32_t sign) {
        const std::uint8_t* r = in + std::size_t(q) * stride;
        for (int i = 0; i < len; ++i) sum[std::size_t(i)] += sign * std::uint32_t(r[i] != 0);
    };
    for (int q = 0; q < std::min(d, count); ++q) add(q, 1);
    for (int q = 0; q < count; ++q) {
        if (q + d < count) add(q + d, 1);
        if (q - d - 1 >= 0) add(q - d - 1, std::uint32_t(-1));
        std::uint8_t* o = out + std::size_t(q) * stride;
        for (int i = 0; i < len; ++i) o[i] = sum[std::size_t(i)] != 0;
    }
}

// One row along x: the window's count slides along the row itself.
void dilateRow(const std::uint8_t* in, std::uint8_t* out, int n, int d) {
    int sum = 0;
    for (int i = 0; i < std::min(d, n); ++i) sum += in[i] != 0;
    for (int i = 0; i < n; ++i) {
        if (i + d < n) sum += in[i + d] != 0;
        if (i - d - 1 >= 0) sum -= in[i - d - 1] != 0;
        out[i] = sum != 0;
    }
}

struct DilateScratch {
    std::vector<std::uint8_t> tmp;
    std::size_t bytes() const { return tmp.capacity(); }
};

}  // namespace

void dilateBox(std::vector<std::uint8_t>& cells, const Dims& c, const Dims& d) {
    // Separable box dilation: a superset of the ellipsoid a radius covers in anisotropic cells.
    ScratchLease<DilateScratch> scratch;
    std::vector<std::uint8_t>& tmp = scratch->tmp;  // every byte is written before it is read
    tmp.resize(cells.size());
    const std::size_t row = std::size_t(c[0]), plane = row * std::size_t(c[1]);
    for (int a = 0; a < 3; ++a) {
        if (d[a] == 0) continue;
        const std::uint8_t* in = cells.data();
        std::uint8_t* out = tmp.data();
        if (a == 0) {
            tbb::parallel_for(tbb::blocked_range<int>(0, c[2]), [&](const tbb::blocked_range<int>& r) {
                for (int k = r.begin(); k != r.end(); ++k)
                    for (int j = 0; j < c[1]; ++j) {
                        const std::size_t o = std::size_t(k) * plane + std::size_t(j) * row;
                        dilateRow(in + o, out + o, c[0], d[0]);
                    }
            });
        } else if (a == 1) {
            tbb::parallel_for(tbb::blocked_range<int>(0, c[2]), [&](const tbb::blocked_range<int>& r) {
                std::vector<std::uint32_t> sum;
                for (int k = r.begin(); k != r.end(); ++k)
                    dilateRows(in + std::size_t(k) * plane, out + std::size_t(k) * plane, row, c[1], c[0], d[1], sum);
            });
        } else {
            // Along z the rows are whole x rows a plane apart; each y row is its own sweep.
            tbb::parallel_for(tbb::blocked_range<int>(0, c[1]), [&](const tbb::blocked_range<int>& r) {
                std::vector<std::uint32_t> sum;
                for (int j = r.begin(); j != r.end(); ++j)
                    dilateRows(in + std::size_t(j) * row, out + std::size_t(j) * row, plane, c[2], c[0], d[2], sum);
            });
        }
        cells.swap(tmp);
    }
}

}  // namespace pv
