// Bit-packed planes of cell (or face) flags and their box dilation: the converter's mask at a bit per cell.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace pv {

// One xy plane of flags, bit i of row j at word i / 64 of that row; bits past nx stay 0.
struct BitPlane {
    int nx = 0, ny = 0, words = 0;  // bits per row, rows, 64-bit words per row
    std::vector<std::uint64_t> bits;

    BitPlane() = default;
    BitPlane(int x, int y) : nx(x), ny(y), words((x + 63) / 64), bits(std::size_t(words) * std::size_t(y), 0) {}
    std::uint64_t* row(int j) { return bits.data() + std::size_t(j) * std::size_t(words); }
    const std::uint64_t* row(int j) const { return bits.data() + std::size_t(j) * std::size_t(words); }
    bool get(int i, int j) const { return (row(j)[i >> 6] >> (i & 63)) & 1u; }
    void set(int i, int j) { row(j)[i >> 6] |= std::uint64_t(1) << (i & 63); }
    std::uint64_t count() const;
};

// Bit i of out = (flags[i] != 0), for i < n; the words past n are left alone.
void packBits(const std::uint8_t* flags, int n, std::uint64_t* out);

// out = in shifted toward lower i by one bit (bit i of out = bit i + 1 of in), over `words` words.
void shiftDown1(const std::uint64_t* in, int words, std::uint64_t* out);

// Box dilation within the plane by dx bits along a row and dy rows, clipped at the plane's edges: with the
// same OR across dz planes it is exactly dilateBox on the byte mask.
void dilatePlane(BitPlane& p, int dx, int dy);

// The cells of a cell plane (nx - 1 by ny - 1) with a flagged corner, from the node flags of its two node planes.
BitPlane cellsWithFlaggedCorner(const BitPlane& nodes0, const BitPlane& nodes1);

// A plane kept as its runs of set bits, for planes that are mostly empty and must wait (the converter's solid cells
// while the strength hysteresis resolves): a few words per run instead of a bit per cell.
struct RunPlane {
    int nx = 0, ny = 0;
    std::vector<int> runs;  // (row, first, last) triples
    static RunPlane of(const BitPlane& p);
    BitPlane bits() const;
};

}  // namespace pv
