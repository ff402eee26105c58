// The streaming converter's passes, shared by convert.cpp and the pass files: plan, mask pass, layout, brick pass.
#pragma once
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cstdint>
#include <vector>

#include "converter/convert.h"
#include "core/clock.h"
#include "core/progress.h"
#include "core/value_histogram.h"

namespace pv {

class SlabReader;
class MaskStream;
class PvbWriter;
class TopologyBuilder;

namespace convert {

// Bricks per run at most: long enough to share planes, short enough to balance two threads.
constexpr int kMaxRun = 8;

struct LeafGrid {
    Dims n;  // leaves per axis
    std::size_t index(int i, int j, int k) const { return (std::size_t(k) * n[1] + j) * n[0] + i; }
    std::size_t count() const { return std::size_t(n[0]) * n[1] * n[2]; }
};

// What every pass needs to know about the lattice and the options, fixed before pass 1.
struct Plan {
    Lattice L;
    Dims cells;
    int rows = 0;        // leaf rows along z: each pass works one at a time
    int capacity = 0;    // planes the readers' windows hold
    WChoice::Kind kind = WChoice::Acceleration;
    double radius = 0;   // mask dilation, world units
    Dims dilation;       // in cells
    LeafGrid leaves;
    float minRate = 0;   // the strength criterion's rate (strengthRate), 0 when it is off
    double vUnit = 1, wUnit = 1;  // what the readers divide v and a user's w by (core/fields.h unitOf)
    std::size_t cellCount() const { return std::size_t(cells[0]) * cells[1] * cells[2]; }
};

// The planes of v that deriving w on node planes [c0, c1) reads: the stencils' reach, twice for b = (grad a) v.
void vPlanes(int c0, int c1, int n, WChoice::Kind kind, int& lo, int& hi);

// Row-parallel loop over the (j, k) node rows of [j0, j1) x [k0, k1).
template <class F>
void forRows(int j0, int j1, int k0, int k1, F&& f) {
    const int nj = j1 - j0;
    if (nj <= 0 || k1 <= k0) return;
    tbb::parallel_for(tbb::blocked_range<int>(0, nj * (k1 - k0)), [&](const tbb::blocked_range<int>& r) {
        for (int q = r.begin(); q != r.end(); ++q) f(j0 + q % nj, k0 + q / nj);
    });
}

// Pass 1's by-products besides the mask itself: per-plane sums of squares of v and w and their fluid nodes (for
// the residual scale) and the largest vorticity magnitude.
struct MaskSums {
    std::vector<double> sumV, sumW;
    std::vector<std::uint64_t> nodesV, nodesW;
    std::uint64_t solidCells = 0, droppedCells = 0;  // never active: no fluid, or a weak line's (core/mask.h)
    float contextMax = 0;
    ValueHistogram context;  // of the fluid nodes' vorticity magnitude, for the context's default top
};

// Pass 1: w plane by plane, face flags, the raw cell mask streamed through the dilation into `mask`.
MaskSums runMaskPass(const Plan& plan, SlabReader& reader, MaskStream& mask, ConvertStats& st, Progress& bar);

// Which leaves get a brick and in which order: the active leaves plus the halo a descent can wander into,
// numbered in the NanoVDB grid's leaf order.
struct BrickLayout {
    double wander = 0;                    // the Newton wander bound the halo was sized for, world units
    std::uint64_t activeLeaves = 0;
    std::vector<std::uint8_t> maskBuffer;  // the finished NanoVDB Mask grid
    std::vector<std::int32_t> leafIndex;   // brick number per leaf of the LeafGrid, -1 for none
    std::size_t leafCount = 0;
};
BrickLayout layoutBricks(const Plan& plan, const std::vector<std::uint8_t>& leafOn, TopologyBuilder& topo);

// Pass 2: bricks for every leaf of the layout, derived run by run and compressed where derived.
void runBrickPass(const Plan& plan, const BrickLayout& layout, SlabReader& reader, PvbWriter& writer, int zstdLevel,
                  ConvertStats& st, Progress& bar);

}  // namespace convert
}  // namespace pv
