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

BitPlane cellsWithFlaggedCorner(const BitPlane& n0, const BitPlane& n1) {
    BitPlane c(n0.nx - 1, n0.ny - 1);
    if (c.nx <= 0 || c.ny <= 0) return c;
    std::vector<std::uint64_t> any(static_cast<std::size_t>(n0.words)), next(any);
    const std::uint64_t tail = tailMask(c.nx);
    for (int j = 0; j < c.ny; ++j) {
        for (int w = 0; w < n0.words; ++w)
            any[std::size_t(w)] = n0.row(j)[w] | n0.row(j + 1)[w] | n1.row(j)[w] | n1.row(j + 1)[w];
        shiftDown1(any.data(), n0.words, next.data());
        std::uint64_t* o = c.row(j);
        for (int w = 0; w < c.words; ++w) o[w] = any[std::size_t(w)] | next[std::size_t(w)];
        o[c.words - 1] &= tail;
    }
    return c;
}

RunPlane RunPlane::of(const BitPlane& p) {
    RunPlane r;
    r.nx = p.nx;
    r.ny = p.ny;
    for (int j = 0; j < p.ny; ++j)
        for (int i = 0; i < p.nx;) {
            if (!p.get(i, j)) {
                // Whole empty words at once: most of a solid plane is fluid.
                if ((i & 63) == 0 && p.row(j)[i >> 6] == 0) i += 64;
                else ++i;
                continue;
            }
            int e = i;
            while (e + 1 < p.nx && p.get(e + 1, j)) ++e;
            r.runs.insert(r.runs.end(), {j, i, e});
            i = e + 1;
        }
    return r;
}

BitPlane RunPlane::bits() const {
    BitPlane p(nx, ny);
    for (std::size_t q = 0; q + 2 < runs.size(); q += 3)
        for (int i = runs[q + 1]; i <= runs[q + 2]; ++i) p.set(i, runs[q]);
    return p;
}

}  // namespace pv
