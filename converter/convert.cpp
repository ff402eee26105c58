// Streaming conversion to .pvb: plans the lattice, runs the mask pass, lays out the bricks, runs the brick pass.
#include "converter/convert.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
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
#include "core/mask.h"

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
    if (!(opts.radius >= 0 && std::isfinite(opts.radius)))
        throw Error("--radius must be a positive number of world units, got " + std::to_string(opts.radius));
    p.radius = opts.radius > 0 ? opts.radius : std::max({L.spacing[0], L.spacing[1], L.spacing[2]});
    p.dilation = maskDilation(p.radius, L);  // refuses a radius beyond the domain, at most the grid's cells
    p.leaves = {{(p.cells[0] + 7) / 8, (p.cells[1] + 7) / 8, (p.cells[2] + 7) / 8}};
    return p;
}

// rms|v| (and rms|w| of a user's w) by a read of the input before pass 1, which needs the units to normalise what
// it derives from and the strength criterion's rate. The planes' sums are added in plane order, as pass 1 and the
// dense path add them, so all three agree.
std::array<double, 2> inputRms(const ReaderFactory& openV, const ConvertOptions& opts, const Plan& plan, ConvertStats& st) {
    ConvertStats read;  // its NaN count would be counted again by pass 1
    SlabReader reader(openV, opts, read, plan.capacity);
    const int n = plan.L.dims[2];
    std::vector<double> sums(std::size_t(n), 0.0), sumsW(std::size_t(n), 0.0);
    std::vector<std::uint64_t> nodes(std::size_t(n), 0), nodesW(std::size_t(n), 0);
    const std::size_t planeNodes = std::size_t(plan.L.dims[0]) * plan.L.dims[1];
    for (int z0 = 0; z0 < n; z0 += plan.capacity) {
        const int z1 = std::min(n, z0 + plan.capacity);
        reader.slide(z0, z1);
        if (z1 < n) reader.prefetch(z1, std::min(n, z1 + plan.capacity));
        tbb::parallel_for(z0, z1, [&](int k) {
            sums[std::size_t(k)] = sumSquares(reader.v().plane(k), reader.v().planeFloats());
            nodes[std::size_t(k)] = fluidNodes(reader.v().plane(k), planeNodes, 3);
            if (reader.w()) {
                sumsW[std::size_t(k)] = sumSquares(reader.w()->plane(k), reader.w()->planeFloats());
                nodesW[std::size_t(k)] = fluidNodes(reader.w()->plane(k), planeNodes, 3);
            }
        });
    }
    st.readSeconds += read.readSeconds;
    st.inputBytes += read.inputBytes;
    // Over the fluid nodes (README "Solids"), as the dense path's rmsNorm.
    double s = 0, sw = 0;
    std::uint64_t count = 0, countW = 0;
    for (int k = 0; k < n; ++k) {
        s += sums[std::size_t(k)];
        sw += sumsW[std::size_t(k)];
        count += nodes[std::size_t(k)];
        countW += nodesW[std::size_t(k)];
    }
    return {count > 0 ? std::sqrt(s / double(count)) : 0.0, countW > 0 ? std::sqrt(sw / double(countW)) : 0.0};
}

// The header's record of the conversion: lattice, w, radius and halo bound, the residual scale, provenance.
PvbInfo headerInfo(const Plan& plan, const convert::MaskSums& sums, const convert::BrickLayout& layout,
                   const ConvertOptions& opts) {
    const Lattice& L = plan.L;
    double sv = 0, sw = 0;
    std::uint64_t nv = 0, nw = 0;
    for (int k = 0; k < L.dims[2]; ++k) {
        sv += sums.sumV[std::size_t(k)];
        sw += sums.sumW[std::size_t(k)];
        nv += sums.nodesV[std::size_t(k)];
        nw += sums.nodesW[std::size_t(k)];
    }
    sv = nv > 0 ? std::sqrt(sv / double(nv)) : 0.0;
    sw = nw > 0 ? std::sqrt(sw / double(nw)) : 0.0;
    PvbInfo info;
    info.lattice = L;
    info.wKind = plan.kind == WChoice::Acceleration ? 0 : plan.kind == WChoice::Jerk ? 1 : plan.kind == WChoice::File ? 2 : 3;
    info.radius = plan.radius;
    info.wander = layout.wander;
    info.fScale = (sv > 0 && sw > 0) ? sv * sw : 1.0;
    info.vScale = sv;
    info.vUnit = plan.vUnit;
    info.wUnit = wUnitOf(plan.kind, plan.vUnit, plan.wUnit);
    info.minStrength = plan.minRate > 0 ? opts.minStrength : 0.0;
    info.contextMax = sums.contextMax > 0 ? sums.contextMax : 1.0;
    const double high = sums.context.quantile(kContextQuantile);
    info.contextHigh = high > 0 ? std::min(high, info.contextMax) : info.contextMax;
    info.contextFill = sums.context.meanSquareFill(info.contextHigh);
    info.provenance = opts.provenance + "w: " + opts.w.name() + "\nradius: " + std::to_string(plan.radius) +
                      "\nmin-strength: " + std::to_string(info.minStrength) + "\nsolid-cells: " +
                      std::to_string(sums.solidCells) + "\ndropped-cells: " + std::to_string(sums.droppedCells) +
                      "\npvcast: " + PV_VERSION + "\n";
    return info;
}

}  // namespace

ConvertStats convertToPvb(const ReaderFactory& openV, const std::string& outPath, const ConvertOptions& opts) {
    auto start = Clock::now();
    ConvertStats st;
    // Liutex needs the whole field at once: the input layer hands the converter its pair as v and a w file.
    if (opts.w.kind == WChoice::Liutex) throw Error("w = liutex is derived from the whole field, not streamed");
    { AtomicFile probe(outPath); }  // fail before any work when the output cannot be written

    auto reader1 = std::make_unique<SlabReader>(openV, opts, st, windowPlanes(opts.w.kind));
    // Memory is bounded by the slab windows (a few dozen whole node planes of v and w), not by the lattice's size.
    checkDims(reader1->lattice().dims, 1, ~std::size_t(0));
    checkDims({reader1->lattice().dims[0], reader1->lattice().dims[1], 6 * windowPlanes(opts.w.kind)}, 3);
    Plan plan = makePlan(reader1->lattice(), opts);
    if (opts.minStrength < 0 || !std::isfinite(opts.minStrength))
        throw Error("--min-strength must be a number >= 0 (0 keeps every line)");
    const std::array<double, 2> rms = inputRms(openV, opts, plan, st);
    plan.vUnit = unitOf(rms[0]);
    plan.wUnit = secondUnitOf(opts.w.kind, plan.vUnit, unitOf(rms[1]));
    reader1->setUnits(plan.vUnit, plan.wUnit);
    if (opts.minStrength > 0) plan.minRate = strengthRate(opts.minStrength, rms[0] / plan.vUnit, plan.L);
    Progress bar("convert", std::size_t(2 * plan.rows), opts.progress);

    std::vector<std::uint8_t> leafOn(plan.leaves.count(), 0);
    TopologyBuilder topo(plan.L);
    MaskStream maskStream(plan.cells, plan.dilation, topo, leafOn);
    const convert::MaskSums sums = convert::runMaskPass(plan, *reader1, maskStream, st, bar);
    reader1.reset();  // its windows go before pass 2's reader allocates its own
    if (st.nonFinite > 0 && !opts.nanToZero)
        throw Error("the input contains " + std::to_string(st.nonFinite) + " NaN/Inf values; refusing (--nan zero "
                    "replaces them by 0, --nan-as-solid leaves their nodes out as no fluid)");
    if (opts.nanToZero && opts.nanAsSolid) throw Error("--nan zero and --nan-as-solid contradict each other");
    st.solidCells = sums.solidCells;
    st.droppedCells = sums.droppedCells;
    const ConvertStats pass1 = st;  // pass 2 reads the same values again

    auto tm = Clock::now();
    const convert::BrickLayout layout = convert::layoutBricks(plan, leafOn, topo);
    st.maskSeconds += since(tm);

    PvbWriter writer(outPath, layout.leafCount);
    const std::uint64_t activeCells = maskStream.activeCells();
    {
        SlabReader reader2(openV, opts, st, plan.capacity);
        reader2.setUnits(plan.vUnit, plan.wUnit);
        convert::runBrickPass(plan, layout, reader2, writer, opts.zstdLevel, st, bar);
        // Published while the reader is still open: the open-input table then still holds every file it reads (a
        // NRRD header's data file too), so an output naming one of them is refused instead of replacing it.
        writer.finish(headerInfo(plan, sums, layout, opts), layout.maskBuffer, activeCells);
    }

    st.nonFinite = pass1.nonFinite;
    st.solidNodes = pass1.solidNodes;
    st.leaves = layout.leafCount;
    st.activeLeaves = layout.activeLeaves;
    st.totalLeaves = plan.leaves.count();
    st.activeCells = activeCells;
    st.activeFraction = double(activeCells) / double(plan.cellCount());
    st.rawBytes = std::uint64_t(layout.leafCount) * kBrickFloats * sizeof(float);
    st.totalSeconds = since(start);
    return st;
}

}  // namespace pv
