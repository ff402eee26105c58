// The converter's pass 2: re-reads v and writes a zstd brick for every leaf of the layout, run by run.
#include <tbb/combinable.h>

#include <algorithm>
#include <functional>

#include "container/brick_codec.h"
#include "container/pvb_file.h"
#include "converter/brick_run.h"
#include "converter/convert_passes.h"
#include "converter/slab_reader.h"

namespace pv {
namespace convert {

namespace {

// The runs of consecutive leaves with bricks along x in leaf row r, at most kMaxRun long.
std::vector<BrickRun> rowRuns(const LeafGrid& lg, const BrickLayout& layout, int r) {
    std::vector<BrickRun> runs;
    for (int lj = 0; lj < lg.n[1]; ++lj)
        for (int li = 0; li < lg.n[0];) {
            if (layout.leafIndex[lg.index(li, lj, r)] < 0) {
                ++li;
                continue;
            }
            int end = li;
            while (end < lg.n[0] && end - li < kMaxRun && layout.leafIndex[lg.index(end, lj, r)] >= 0) ++end;
            runs.push_back({lj, li, end});
            li = end;
        }
    return runs;
}

}  // namespace

void runBrickPass(const Plan& plan, const BrickLayout& layout, SlabReader& reader, PvbWriter& writer, int zstdLevel,
                  ConvertStats& st, Progress& bar) {
    const Lattice& L = plan.L;
    const Dims& n = L.dims;
    const LeafGrid& lg = plan.leaves;
    auto rowHasBricks = [&](int r) {
        for (int lj = 0; lj < lg.n[1]; ++lj)
            for (int li = 0; li < lg.n[0]; ++li)
                if (layout.leafIndex[lg.index(li, lj, r)] >= 0) return true;
        return false;
    };
    for (int r = 0; r < plan.rows; ++r) {
        const int own0 = r * kLeafDim, nodeEnd = std::min(n[2], own0 + kLeafDim + 1);
        const std::vector<BrickRun> runs = rowRuns(lg, layout, r);
        if (runs.empty()) {
            bar.add(1);
            continue;
        }
        int z0, z1;
        vPlanes(own0, nodeEnd, n[2], plan.kind, z0, z1);
        reader.slide(z0, z1);
        for (int next = r + 1; next < plan.rows; ++next)
            if (rowHasBricks(next)) {
                vPlanes(next * kLeafDim, std::min(n[2], next * kLeafDim + kLeafDim + 1), n[2], plan.kind, z0, z1);
                reader.prefetch(z0, z1);
                break;
            }
        auto t = Clock::now();
        const FieldBox vbox = reader.v().box();
        const FieldBox userBox = reader.w() ? reader.w()->box() : FieldBox{};
        tbb::combinable<double> deriveTime([] { return 0.0; }), compressTime([] { return 0.0; });
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, runs.size(), 1), [&](const tbb::blocked_range<std::size_t>& rr) {
            thread_local RunDeriver deriver;
            thread_local Brick b;
            for (std::size_t ri = rr.begin(); ri != rr.end(); ++ri) {
                auto td = Clock::now();
                const BrickRun& run = runs[ri];
                deriver.derive(vbox, reader.w() ? &userBox : nullptr, plan.kind, L.spacing, run, own0);
                for (int li = run.li0; li < run.li1; ++li) {
                    deriver.fill(vbox, li, b);
                    auto tc = Clock::now();
                    deriveTime.local() += std::chrono::duration<double>(tc - td).count();
                    writer.writeBrick(std::size_t(layout.leafIndex[lg.index(li, run.lj, r)]), encodeBrick(b, zstdLevel));
                    td = Clock::now();
                    compressTime.local() += std::chrono::duration<double>(td - tc).count();
                }
            }
        });
        // The workers' summed times, shared out over this row's wall-clock time.
        double total = since(t), d = deriveTime.combine(std::plus<double>()), c = compressTime.combine(std::plus<double>());
        double share = d + c > 0 ? c / (d + c) : 0.0;
        st.compressSeconds += total * share;
        st.deriveSeconds += total * (1 - share);
        bar.add(1);
    }
}

}  // namespace convert
}  // namespace pv
