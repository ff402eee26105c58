// The converter's pass 1: derives w plane by plane, tests faces, and streams the raw cell mask into the topology.
#include <tbb/combinable.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "converter/convert_passes.h"
#include "converter/mask_stream.h"
#include "converter/slab_reader.h"
#include "core/cell_bits.h"
#include "core/cell_components.h"
#include "container/brick_codec.h"
#include "core/mask.h"

namespace pv {
namespace convert {

void vPlanes(int c0, int c1, int n, WChoice::Kind kind, int& lo, int& hi) {
    stencilReach(c0, c1, n, lo, hi);
    if (kind == WChoice::Jerk) stencilReach(lo, hi, n, lo, hi);
}

namespace {

// The v planes leaf row r needs: w is derived on [8r + 1, 8r + 9) (row 0 from 0) and faces are tested from 8r.
void rowPlanes(const Plan& plan, int r, int& z0, int& z1) {
    const int own0 = r * kLeafDim, nodeEnd = std::min(plan.cells[2], own0 + kLeafDim) + 1;
    vPlanes(r == 0 ? 0 : own0 + 1, nodeEnd, plan.L.dims[2], plan.kind, z0, z1);
    z0 = std::min(z0, own0);
}

}  // namespace

// Leaf row r owns cell planes [8r, 8r + 8) and needs w on node planes [8r, 8r + 9); the planes below 8r + 1
// were derived by the previous row, and so were the z-faces of plane 8r.
MaskSums runMaskPass(const Plan& plan, SlabReader& reader, MaskStream& mask, ConvertStats& st, Progress& bar) {
    const Lattice& L = plan.L;
    const Dims& n = L.dims;
    const Dims& cells = plan.cells;
    const WChoice::Kind kind = plan.kind;
    MaskSums sums;
    sums.sumV.assign(std::size_t(n[2]), 0.0);
    sums.sumW.assign(std::size_t(n[2]), 0.0);
    sums.nodesV.assign(std::size_t(n[2]), 0);
    sums.nodesW.assign(std::size_t(n[2]), 0);
    tbb::combinable<float> contextMax([] { return 0.f; });
    tbb::combinable<ValueHistogram> contextHist;

    PlaneWindow wWin(n, kLeafDim + 1);
    std::optional<PlaneWindow> aWin;  // a = Jv for w = b, with the margin b's stencils read
    if (kind == WChoice::Jerk) aWin.emplace(n, kLeafDim + 1 + 4);
    std::vector<BitPlane> fx(kLeafDim, BitPlane(n[0], n[1] - 1)), fy(kLeafDim, BitPlane(n[0], n[1]));
    std::vector<BitPlane> fz(kLeafDim + 1, BitPlane(n[0], n[1] - 1));
    // Sign codes of f = v x w on the node planes [own0, nodeEnd), beside wWin.
    const std::size_t planeNodes = std::size_t(n[0]) * n[1];
    std::vector<std::uint8_t> codeWin(planeNodes * (kLeafDim + 1));
    // The strength hysteresis needs every plane's candidates before any is final: they wait as runs.
    std::optional<CellComponents> groups;
    if (plan.minRate > 0) groups.emplace(cells);
    std::vector<RunPlane> solidRuns;
    for (int r = 0; r < plan.rows; ++r) {
        const int own0 = r * kLeafDim, cellEnd = std::min(cells[2], own0 + kLeafDim), nodeEnd = cellEnd + 1;
        const int wFrom = r == 0 ? 0 : own0 + 1;
        int z0, z1;
        rowPlanes(plan, r, z0, z1);
        reader.slide(z0, z1);
        if (r + 1 < plan.rows) {
            rowPlanes(plan, r + 1, z0, z1);
            reader.prefetch(z0, z1);
        }
        auto t = Clock::now();
        const FieldBox vbox = reader.v().box();
        FieldBox second;
        if (kind == WChoice::File || kind == WChoice::Material) second = reader.w()->box();
        if (aWin) {
            int a0, a1;
            stencilReach(wFrom, nodeEnd, n[2], a0, a1);
            int from = aWin->slide(a0, a1);
            forRows(0, n[1], from, a1, [&](int j, int k) {
                deriveRow(vbox, nullptr, WChoice::Acceleration, L.spacing, j, k, 0, n[0], aWin->at(0, j, k), nullptr, nullptr);
            });
            second = aWin->box();
        }
        wWin.slide(own0, nodeEnd);
        if (r > 0) std::copy_n(&codeWin[planeNodes * kLeafDim], planeNodes, codeWin.begin());
        const CodeBox codes{codeWin.data(), {0, 0, own0}, {n[0], n[1], nodeEnd - own0}};
        forRows(0, n[1], wFrom, nodeEnd, [&](int j, int k) {
            thread_local std::vector<float> ctx;
            ctx.resize(std::size_t(n[0]));
            deriveRow(vbox, &second, kind, L.spacing, j, k, 0, n[0], wWin.at(0, j, k), ctx.data(), nullptr);
            signCodeRow(vbox.at(0, j, k), wWin.at(0, j, k), n[0], &codeWin[planeNodes * std::size_t(k - own0) + std::size_t(j) * n[0]]);
            float& m = contextMax.local();
            for (float c : ctx) m = std::max(m, c);
            ValueHistogram& h = contextHist.local();
            const float* v = vbox.at(0, j, k);
            for (int i = 0; i < n[0]; ++i)
                if (std::isfinite(v[3 * i])) h.add(ctx[std::size_t(i)]);
        });
        tbb::parallel_for(wFrom, nodeEnd, [&](int k) {
            sums.sumV[std::size_t(k)] = sumSquares(reader.v().plane(k), wWin.planeFloats());
            sums.sumW[std::size_t(k)] = sumSquares(wWin.plane(k), wWin.planeFloats());
            sums.nodesV[std::size_t(k)] = fluidNodes(reader.v().plane(k), planeNodes, 3);
            sums.nodesW[std::size_t(k)] = fluidNodes(wWin.plane(k), planeNodes, 3);
        });
        st.deriveSeconds += since(t);

        t = Clock::now();
        const FieldBox wbox = wWin.box();
        if (r > 0) std::swap(fz[0], fz[kLeafDim]);
        // Faces with normal x and y at node planes [own0, cellEnd), with normal z at [wFrom, nodeEnd).
        forRows(0, n[1], own0, nodeEnd, [&](int j, int k) {
            thread_local std::vector<std::uint8_t> flags;
            flags.resize(std::size_t(n[0]));
            if (k < cellEnd && j < cells[1]) {
                faceRow(vbox, wbox, codes, 0, 0, j, k, n[0], flags.data());
                packBits(flags.data(), n[0], fx[std::size_t(k - own0)].row(j));
            }
            if (k < cellEnd) {
                faceRow(vbox, wbox, codes, 1, 0, j, k, cells[0], flags.data());
                packBits(flags.data(), cells[0], fy[std::size_t(k - own0)].row(j));
            }
            if (k >= wFrom && j < cells[1]) {
                faceRow(vbox, wbox, codes, 2, 0, j, k, cells[0], flags.data());
                packBits(flags.data(), cells[0], fz[std::size_t(k - own0)].row(j));
            }
        });
        // A cell is a candidate when any of its six faces may vanish, it is fluid and it passes the strength
        // criterion; with the criterion on, the candidates wait for the groups to resolve (core/cell_components.h).
        auto flaggedNodes = [&](int k) {
            BitPlane p(n[0], n[1]);
            const std::uint8_t* planeCodes = &codeWin[planeNodes * std::size_t(k - own0)];
            for (int j = 0; j < n[1]; ++j)
                for (int i = 0; i < n[0]; ++i)
                    if (planeCodes[std::size_t(j) * n[0] + i] == kNoFluidCode) p.set(i, j);
            return p;
        };
        for (int k = own0; k < cellEnd; ++k) {
            BitPlane c(cells[0], cells[1]);
            const BitPlane &X = fx[std::size_t(k - own0)], &Y = fy[std::size_t(k - own0)];
            const BitPlane &Z0 = fz[std::size_t(k - own0)], &Z1 = fz[std::size_t(k - own0 + 1)];
            const std::uint64_t tail = (cells[0] & 63) ? (std::uint64_t(1) << (cells[0] & 63)) - 1 : ~std::uint64_t(0);
            tbb::parallel_for(0, cells[1], [&](int j) {
                thread_local std::vector<std::uint64_t> next;
                next.resize(std::size_t(X.words));
                shiftDown1(X.row(j), X.words, next.data());
                std::uint64_t* o = c.row(j);
                for (int w = 0; w < c.words; ++w)
                    o[w] = X.row(j)[w] | next[std::size_t(w)] | Y.row(j)[w] | Y.row(j + 1)[w] | Z0.row(j)[w] | Z1.row(j)[w];
                o[c.words - 1] &= tail;
            });
            clearWeakCells(c, vbox, k, L, plan.minRate);
            BitPlane solid = cellsWithFlaggedCorner(flaggedNodes(k), flaggedNodes(k + 1));
            for (std::size_t w = 0; w < c.bits.size(); ++w) c.bits[w] &= ~solid.bits[w];
            sums.solidCells += solid.count();
            if (groups) {
                BitPlane strong = c;
                clearWeakCells(strong, vbox, k, L, kStrongFactor * plan.minRate);
                groups->addPlane(c, strong, X, Y, Z0);
                solidRuns.push_back(RunPlane::of(solid));
            } else {
                mask.push(std::move(c), std::move(solid));
            }
        }
        st.maskSeconds += since(t);
        bar.add(1);
    }
    if (groups) {
        auto t = Clock::now();
        groups->resolve();
        for (int k = 0; k < cells[2]; ++k) {
            BitPlane kept, dropped;
            groups->plane(k, kept, dropped);
            BitPlane exclude = solidRuns[std::size_t(k)].bits();
            for (std::size_t w = 0; w < exclude.bits.size(); ++w) exclude.bits[w] |= dropped.bits[w];
            mask.push(std::move(kept), std::move(exclude));
        }
        sums.droppedCells = groups->droppedCells();
        st.maskSeconds += since(t);
    }
    sums.contextMax = contextMax.combine([](float x, float y) { return std::max(x, y); });
    contextHist.combine_each([&](const ValueHistogram& h) { sums.context.add(h); });
    return sums;
}

}  // namespace convert
}  // namespace pv
