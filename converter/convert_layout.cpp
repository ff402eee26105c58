// Between the converter's passes: the halo leaves around the active ones, the finished topology, brick numbers.
#include <nanovdb/NanoVDB.h>
#include <nanovdb/util/GridHandle.h>

#include <algorithm>
#include <cmath>

#include "container/halo.h"
#include "converter/convert_passes.h"
#include "converter/topology.h"
#include "core/mask.h"

namespace pv {
namespace convert {

BrickLayout layoutBricks(const Plan& plan, const std::vector<std::uint8_t>& leafOn, TopologyBuilder& topo) {
    const Lattice& L = plan.L;
    const LeafGrid& lg = plan.leaves;
    BrickLayout out;
    // Halo leaves: every leaf a descent seeded in an active cell can wander into.
    out.wander = newtonWander(plan.radius, L);
    for (auto x : leafOn) out.activeLeaves += x;
    Dims leafHalo;
    for (int a = 0; a < 3; ++a)
        leafHalo[a] = std::min((int(std::min(std::ceil(out.wander / L.spacing[a]), 1e9)) + 1 + 7) / 8, lg.n[a]);
    std::vector<std::uint8_t> dataLeaf = leafOn;
    dilateBox(dataLeaf, lg.n, leafHalo);
    for (int k = 0; k < lg.n[2]; ++k)
        for (int j = 0; j < lg.n[1]; ++j)
            for (int i = 0; i < lg.n[0]; ++i)
                if (dataLeaf[lg.index(i, j, k)]) topo.touchLeaf(i * 8, j * 8, k * 8);
    out.maskBuffer = topo.finish();
    // The leaf order of the NanoVDB grid decides brick numbers.
    out.leafIndex.assign(lg.count(), -1);
    nanovdb::HostBuffer buf = nanovdb::HostBuffer::create(out.maskBuffer.size());
    std::copy(out.maskBuffer.begin(), out.maskBuffer.end(), buf.data());
    nanovdb::GridHandle<nanovdb::HostBuffer> h(std::move(buf));
    const auto* g = h.grid<nanovdb::ValueMask>();
    const auto* leaves = g->tree().getFirstLeaf();
    out.leafCount = g->tree().nodeCount(0);
    for (std::size_t i = 0; i < out.leafCount; ++i) {
        nanovdb::Coord o = leaves[i].origin();
        out.leafIndex[lg.index(o[0] / 8, o[1] / 8, o[2] / 8)] = std::int32_t(i);
    }
    return out;
}

}  // namespace convert
}  // namespace pv
