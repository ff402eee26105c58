// The streaming mask: xy dilation on arrival, z dilation over a window of 2 d + 1 planes, leaves to OpenVDB.
#include "converter/mask_stream.h"

#include <algorithm>

#include "converter/topology.h"

namespace pv {

MaskStream::MaskStream(const Dims& cells, const Dims& dilation, TopologyBuilder& topo, std::vector<std::uint8_t>& leafOn)
    : cells_(cells), dil_(dilation), topo_(topo), leafOn_(leafOn) {}

void MaskStream::push(BitPlane raw, BitPlane exclude) {
    dilatePlane(raw, dil_[0], dil_[1]);
    raw_.push_back(std::move(raw));
    exclude_.push_back(std::move(exclude));
    ++pushed_;
    // Plane k needs raw planes up to k + dz (or the last one).
    while (emitted_ < cells_[2] && (pushed_ == cells_[2] || emitted_ + dil_[2] < pushed_)) emit(emitted_++);
    while (rawZ0_ < emitted_ - dil_[2]) {
        raw_.pop_front();
        ++rawZ0_;
    }
}

void MaskStream::emit(int k) {
    BitPlane out = raw_[std::size_t(k - rawZ0_)];
    for (int q = std::max(0, k - dil_[2]); q <= std::min(cells_[2] - 1, k + dil_[2]); ++q) {
        if (q == k) continue;
        const BitPlane& p = raw_[std::size_t(q - rawZ0_)];
        for (std::size_t w = 0; w < out.bits.size(); ++w) out.bits[w] |= p.bits[w];
    }
    const BitPlane& ex = exclude_.front();
    for (std::size_t w = 0; w < out.bits.size(); ++w) out.bits[w] &= ~ex.bits[w];
    exclude_.pop_front();
    activeCells_ += out.count();
    leafRow_.push_back(std::move(out));
    if (int(leafRow_.size()) == 8 || k == cells_[2] - 1) flushLeafRow(k / 8);
}

void MaskStream::flushLeafRow(int r) {
    const int lx = (cells_[0] + 7) / 8, ly = (cells_[1] + 7) / 8;
    const int W = leafRow_[0].words;
    std::vector<std::uint64_t> any(static_cast<std::size_t>(W));
    for (int lj = 0; lj < ly; ++lj) {
        // Which leaves of this leaf row hold any cell: the OR of their rows, a byte per leaf.
        std::fill(any.begin(), any.end(), 0);
        for (const BitPlane& p : leafRow_)
            for (int y = lj * 8; y < std::min(cells_[1], lj * 8 + 8); ++y)
                for (int w = 0; w < W; ++w) any[std::size_t(w)] |= p.row(y)[w];
        for (int li = 0; li < lx; ++li) {
            if (((any[std::size_t(li / 8)] >> (8 * (li % 8))) & 0xFF) == 0) continue;
            std::uint64_t words[8] = {};
            for (int z = 0; z < int(leafRow_.size()); ++z)
                for (int y = 0; y < 8 && lj * 8 + y < cells_[1]; ++y) {
                    unsigned byte = unsigned(leafRow_[std::size_t(z)].row(lj * 8 + y)[li / 8] >> (8 * (li % 8))) & 0xFFu;
                    for (; byte; byte &= byte - 1) words[__builtin_ctz(byte)] |= std::uint64_t(1) << (y * 8 + z);
                }
            topo_.activateLeaf(li * 8, lj * 8, r * 8, words);
            leafOn_[(std::size_t(r) * ly + lj) * lx + li] = 1;
        }
    }
    leafRow_.clear();
}

}  // namespace pv
