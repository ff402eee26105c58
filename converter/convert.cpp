// Streaming conversion to .pvb: plans the lattice, runs the mask pass, lays out the bricks, runs the brick pass.
#include "converter/convert.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "container/brick_codec.h"
#include "container/pvb_file.h"
#include "converter/convert_passes.h"
#include "converter/mask_stream.h"
#include "converter/slab_reader.h"
#include "converter/topology.h"
#include "core/atomic_file.h"
#include "core/error.h"

namespace pv {

namespace {

using convert::Plan;

// Planes the readers' windows hold: 9 node planes and 2 (a) or 4 (b) on either side; the one-sided stencils'
// longer reach only occurs where the lattice's end clips the range, so it never needs more.
int windowPlanes(WChoice::Kind kind) { return kLeafDim + 1 + 2 * (kind == WChoice::Jerk ? 4 : 2); }

Plan makePlan(const Lattice& L, const ConvertOptions& opts) {
    Plan p;
    p.L = L;
    const Dims& n = L.dims;
    p.cells = {n[0] - 1, n[1] - 1, n[2] - 1};
    p.rows = (p.cells[2] + kLeafDim - 1) / kLeafDim;
    p.kind = opts.w.kind;
    p.capacity = windowPlanes(p.kind);
    p.radius = opts.radius > 0 ? opts.radius : std::max({L.spacing[0], L.spacing[1], L.spacing[2]});
    for (int a = 0; a < 3; ++a) p.dilation[a] = int(std::ceil(p.radius / L.spacing[a] - 1e-9));
    p.leaves = {{(p.cells[0] + 7) / 8, (p.cells[1] + 7) / 8, (p.cells[2] + 7) / 8}};
    return p;
}

// The header's record of the conversion: lattice, w, radius and halo bound, the residual scale, provenance.
PvbInfo headerInfo(const Plan& plan, const convert::MaskSums& sums, const convert::BrickLayout& layout,
                   const ConvertOptions& opts) {
    const Lattice& L = plan.L;
    double sv = 0, sw = 0;
    for (int k = 0; k < L.dims[2]; ++k) {
        sv += sums.sumV[std::size_t(k)];
        sw += sums.sumW[std::size_t(k)];
    }
    sv = std::sqrt(sv / double(L.nodeCount()));
    sw = std::sqrt(sw / double(L.nodeCount()));
    PvbInfo info;
    info.lattice = L;
    info.wKind = plan.kind == WChoice::Acceleration ? 0 : (plan.kind == WChoice::Jerk ? 1 : 2);
    info.radius = plan.radius;
    info.wander = layout.wander;
    info.fScale = (sv > 0 && sw > 0) ? sv * sw : 1.0;
    info.contextMax = sums.contextMax > 0 ? sums.contextMax : 1.0;
    info.provenance = opts.provenance + "w: " + opts.w.name() + "\nradius: " + std::to_string(plan.radius) +
                      "\npvcast: " + PV_VERSION + "\n";
    return info;
}

}  // namespace

ConvertStats convertToPvb(const ReaderFactory& openV, const std::string& outPath, const ConvertOptions& opts) {
    auto start = convert::Clock::now();
    ConvertStats st;
    { AtomicFile probe(outPath); }  // fail before any work when the output cannot be written

    auto reader1 = std::make_unique<SlabReader>(openV, opts, st, windowPlanes(opts.w.kind));
    const Plan plan = makePlan(reader1->lattice(), opts);
    // Only the dims check: memory is bounded by the slab windows, not by the lattice's size.
    checkDims(plan.L.dims, 1, ~std::size_t(0));
    Progress bar("convert", std::size_t(2 * plan.rows), opts.progress);

    std::vector<std::uint8_t> leafOn(plan.leaves.count(), 0);
    TopologyBuilder topo(plan.L);
    MaskStream maskStream(plan.cells, plan.dilation, topo, leafOn);
    const convert::MaskSums sums = convert::runMaskPass(plan, *reader1, maskStream, st, bar);
    reader1.reset();  // its windows go before pass 2's reader allocates its own
    if (st.nonFinite > 0 && !opts.nanToZero)
        throw Error("the input contains " + std::to_string(st.nonFinite) + " NaN/Inf values; refusing (--nan zero replaces them by 0)");

    auto tm = convert::Clock::now();
    const convert::BrickLayout layout = convert::layoutBricks(plan, leafOn, topo);
    st.maskSeconds += convert::since(tm);

    PvbWriter writer(outPath, layout.leafCount);
    {
        SlabReader reader2(openV, opts, st, plan.capacity);
        convert::runBrickPass(plan, layout, reader2, writer, opts.zstdLevel, st, bar);
    }
    const std::uint64_t activeCells = maskStream.activeCells();
    writer.finish(headerInfo(plan, sums, layout, opts), layout.maskBuffer, activeCells);

    st.leaves = layout.leafCount;
    st.activeLeaves = layout.activeLeaves;
    st.totalLeaves = plan.leaves.count();
    st.activeCells = activeCells;
    st.activeFraction = double(activeCells) / double(plan.cellCount());
    st.rawBytes = std::uint64_t(layout.leafCount) * kBrickFloats * sizeof(float);
    st.totalSeconds = convert::since(start);
    return st;
}

}  // namespace pv
