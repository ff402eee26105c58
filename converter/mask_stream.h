// Streams raw cell-mask planes through the box dilation into the topology, holding only the planes it spans.
#pragma once
#include <cstdint>
#include <deque>
#include <vector>

#include "core/cell_bits.h"
#include "core/grid.h"

namespace pv {

class TopologyBuilder;

class MaskStream {
public:
    // cells: the lattice's cell dims; dilation: cells added along each axis. Active cells go to `topo`, and
    // leafOn (one byte per leaf, x fastest, ceil(cells / 8) per axis) gets 1 for every leaf holding one.
    MaskStream(const Dims& cells, const Dims& dilation, TopologyBuilder& topo, std::vector<std::uint8_t>& leafOn);

    // The raw (undilated) flags of cell plane k, and the cells of plane k the dilation must not reach (no fluid, or
    // a dropped weak line's: core/mask.h computeMask); planes must arrive in order 0, 1, ..., cells[2] - 1.
    void push(BitPlane raw, BitPlane exclude);
    std::uint64_t activeCells() const { return activeCells_; }

private:
    void emit(int k);         // plane k of the dilated mask, once every raw plane it ORs has arrived
    void flushLeafRow(int r); // the eight dilated planes of leaf row r, into the topology

    Dims cells_, dil_;
    TopologyBuilder& topo_;
    std::vector<std::uint8_t>& leafOn_;
    std::deque<BitPlane> raw_;  // xy-dilated raw planes [rawZ0_, pushed_)
    std::deque<BitPlane> exclude_;  // the exclusions of planes [emitted_, pushed_)
    int rawZ0_ = 0, pushed_ = 0, emitted_ = 0;
    std::vector<BitPlane> leafRow_;  // dilated planes of the leaf row being assembled
    std::uint64_t activeCells_ = 0;
};

}  // namespace pv
