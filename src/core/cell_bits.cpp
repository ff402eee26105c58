// Word-parallel box dilation of bit planes: 64 cells per operation instead of one byte each.
#include "core/cell_bits.h"

#include <algorithm>

namespace pv {

namespace {

// Keeps bits [0, nx) of the last word of a row.
inline std::uint64_t tailMask(int nx) { return (nx & 63) ? (std::uint64_t(1) << (nx & 63)) - 1 : ~std::uint64_t(0); }

}  // namespace

std::uint64_t BitPlane::count() const {
    std::uint64_t c = 0;
    for (std::uint64_t w : bits) c += std::uint64_t(__builtin_popcountll(w));
    return c;
}

void packBits(const std::uint8_t* flags, int n, std::uint64_t* out) {
    for (int w = 0; w * 64 < n; ++w) {
        std::uint64_t word = 0;
        int end = std::min(64, n - w * 64);
        for (int b = 0; b < end; ++b) word |= std::uint64_t(flags[w * 64 + b] != 0) << b;
        out[w] = word;
    }
}

void shiftDown1(const std::uint64_t* in, int words, std::uint64_t* out) {
    for (int w = 0; w < words; ++w) out[w] = (in[w] >> 1) | (w + 1 < words ? in[w + 1] << 63 : 0);
}

void dilatePlane(BitPlane& p, int dx, int dy) {
    if (p.nx == 0 || p.ny == 0) return;
    const int W = p.words;
    const std::uint64_t tail = tailMask(p.nx);
    if (dx > 0) {
        std::vector<std::uint64_t> up(static_cast<std::size_t>(W)), down(up), tmp(up);
        for (int j = 0; j < p.ny; ++j) {
            std::uint64_t* r = p.row(j);
            std::copy(r, r + W, up.begin());
            std::copy(r, r + W, down.begin());
            // After step s, `up` holds the row shifted by s toward higher i and `down` toward lower i.
            for (int s = 0; s < dx; ++s) {
                for (int w = W - 1; w >= 0; --w) up[w] = (up[w] << 1) | (w > 0 ? up[w - 1] >> 63 : 0);
                shiftDown1(down.data(), W, tmp.data());
                down.swap(tmp);
                for (int w = 0; w < W; ++w) r[w] |= up[w] | down[w];
            }
            r[W - 1] &= tail;
        }
    }
    if (dy > 0) {
        std::vector<std::uint64_t> out(p.bits.size());
        for (int j = 0; j < p.ny; ++j) {
            std::uint64_t* o = out.data() + std::size_t(j) * W;
            for (int q = std::max(0, j - dy); q <= std::min(p.ny - 1, j + dy); ++q) {
                const std::uint64_t* r = p.row(q);
                for (int w = 0; w < W; ++w) o[w] |= r[w];
            }
        }
        p.bits.swap(out);
    }
}

}  // namespace pv
