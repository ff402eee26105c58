// Streaming conversion to .pvb: pass 1 streams the PV mask into the topology, pass 2 re-reads and writes the bricks.
#include "converter/convert.h"

#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "converter/brick_run.h"
#include "converter/mask_stream.h"
#include "converter/plane_window.h"
#include "converter/slab_reader.h"
#include "container/brick_codec.h"
#include "core/cell_bits.h"
#include "core/error.h"
#include "core/mask.h"
#include "core/progress.h"
#include "container/halo.h"
#include "container/pvb_file.h"
#include "converter/topology.h"

namespace pv {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The planes of v that deriving w on node planes [c0, c1) reads: the stencils' reach, twice for b = (grad a) v.
void vPlanes(int c0, int c1, int n, WChoice::Kind kind, int& lo, int& hi) {
    stencilReach(c0, c1, n, lo, hi);
    if (kind == WChoice::Jerk) stencilReach(lo, hi, n, lo, hi);
}

struct LeafGrid {
    Dims n;  // leaves per axis
    std::size_t index(int i, int j, int k) const { return (std::size_t(k) * n[1] + j) * n[0] + i; }
    std::size_t count() const { return std::size_t(n[0]) * n[1] * n[2]; }
};

// Bricks per run at most: long enough to share planes, short enough to balance two threads.
constexpr int kMaxRun = 8;

// Row-parallel loop over the (j, k) node rows of [j0, j1) x [k0, k1).
template <class F>
void forRows(int j0, int j1, int k0, int k1, F&& f) {
    const int nj = j1 - j0;
    if (nj <= 0 || k1 <= k0) return;
    tbb::parallel_for(tbb::blocked_range<int>(0, nj * (k1 - k0)), [&](const tbb::blocked_range<int>& r) {
        for (int q = r.begin(); q != r.end(); ++q) f(j0 + q % nj, k0 + q / nj);
    });
}

}  // namespace

ConvertStats convertToPvb(const ReaderFactory& openV, const std::string& outPath, const ConvertOptions& opts) {
    auto start = Clock::now();
    ConvertStats st;
    { AtomicFile probe(outPath); }  // fail before any work when the output cannot be written

    // 9 node planes and 2 (a) or 4 (b) on either side; the one-sided stencils' longer reach only occurs where the
    // lattice's end clips the range, so it never needs more.
    const int capacity = kLeafDim + 1 + 2 * (opts.w.kind == WChoice::Jerk ? 4 : 2);
    auto reader1 = std::make_unique<SlabReader>(openV, opts, st, capacity);
    const Lattice L = reader1->lattice();
    const Dims& n = L.dims;
    // Memory is bounded by the slab windows (a few dozen whole node planes of v and w), not by the lattice's size.
    checkDims(n, 1, ~std::size_t(0));
    checkDims({n[0], n[1], 6 * capacity}, 3);
    const Dims cells{n[0] - 1, n[1] - 1, n[2] - 1};
    const std::size_t cellCount = std::size_t(cells[0]) * cells[1] * cells[2];
    const int rows = (cells[2] + kLeafDim - 1) / kLeafDim;
    const WChoice::Kind kind = opts.w.kind;
    std::vector<double> sumV(std::size_t(n[2]), 0.0), sumW(std::size_t(n[2]), 0.0);
    tbb::combinable<float> contextMax([] { return 0.f; });
    Progress bar("convert", std::size_t(2 * rows), opts.progress);

    if (!(opts.radius >= 0 && std::isfinite(opts.radius)))
        throw Error("--radius must be a positive number of world units, got " + std::to_string(opts.radius));
    double radius = opts.radius > 0 ? opts.radius : std::max({L.spacing[0], L.spacing[1], L.spacing[2]});
    const Dims dil = maskDilation(radius, L);  // refuses a radius beyond the domain, at most the grid's cells
    LeafGrid lg{{(cells[0] + 7) / 8, (cells[1] + 7) / 8, (cells[2] + 7) / 8}};
    std::vector<std::uint8_t> leafOn(lg.count(), 0);
    TopologyBuilder topo(L);
    MaskStream maskStream(cells, dil, topo, leafOn);

    // The v planes a leaf row needs: pass 1 derives w on [8r + 1, 8r + 9) (row 0 from 0) and tests faces from 8r.
    auto pass1Planes = [&](int r, int& z0, int& z1) {
        const int own0 = r * kLeafDim, nodeEnd = std::min(cells[2], own0 + kLeafDim) + 1;
        vPlanes(r == 0 ? 0 : own0 + 1, nodeEnd, n[2], kind, z0, z1);
        z0 = std::min(z0, own0);
    };
    // ---- pass 1: w plane by plane, face flags, the raw cell mask streamed through the dilation.
    // Leaf row r owns cell planes [8r, 8r + 8) and needs w on node planes [8r, 8r + 9); the planes below 8r + 1
    // were derived by the previous row, and so were the z-faces of plane 8r.
    // Its buffers live in this block, so pass 2's reader does not sit on top of them.
    {
        PlaneWindow wWin(n, kLeafDim + 1);
        std::optional<PlaneWindow> aWin;  // a = Jv for w = b, with the margin b's stencils read
        if (kind == WChoice::Jerk) aWin.emplace(n, kLeafDim + 1 + 4);
        std::vector<BitPlane> fx(kLeafDim, BitPlane(n[0], n[1] - 1)), fy(kLeafDim, BitPlane(n[0], n[1]));
        std::vector<BitPlane> fz(kLeafDim + 1, BitPlane(n[0], n[1] - 1));
        // Sign codes of f = v x w on the node planes [own0, nodeEnd), beside wWin.
        const std::size_t planeNodes = std::size_t(n[0]) * n[1];
        std::vector<std::uint8_t> codeWin(planeNodes * (kLeafDim + 1));
        for (int r = 0; r < rows; ++r) {
            const int own0 = r * kLeafDim, cellEnd = std::min(cells[2], own0 + kLeafDim), nodeEnd = cellEnd + 1;
            const int wFrom = r == 0 ? 0 : own0 + 1;
            int z0, z1;
            pass1Planes(r, z0, z1);
            reader1->slide(z0, z1);
            if (r + 1 < rows) {
                pass1Planes(r + 1, z0, z1);
                reader1->prefetch(z0, z1);
            }
            auto t = Clock::now();
            const FieldBox vbox = reader1->v().box();
            FieldBox second;
            if (kind == WChoice::File) second = reader1->w()->box();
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
            });
            tbb::parallel_for(wFrom, nodeEnd, [&](int k) {
                sumV[std::size_t(k)] = sumSquares(reader1->v().plane(k), wWin.planeFloats());
                sumW[std::size_t(k)] = sumSquares(wWin.plane(k), wWin.planeFloats());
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
            // A cell is active when any of its six faces may vanish.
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
                maskStream.push(std::move(c));
            }
            st.maskSeconds += since(t);
            bar.add(1);
        }
    }
    reader1.reset();
    if (st.nonFinite > 0 && !opts.nanToZero)
        throw Error("the input contains " + std::to_string(st.nonFinite) + " NaN/Inf values; refusing (--nan zero replaces them by 0)");

    auto tm = Clock::now();
    // Halo leaves: every leaf a descent seeded in an active cell can wander into.
    double wander = newtonWander(radius, L);
    std::uint64_t activeLeaves = 0;
    for (auto x : leafOn) activeLeaves += x;
    Dims leafHalo;
    for (int a = 0; a < 3; ++a) leafHalo[a] = std::min((int(std::min(std::ceil(wander / L.spacing[a]), 1e9)) + 1 + 7) / 8, lg.n[a]);
    std::vector<std::uint8_t> dataLeaf = leafOn;
    dilateBox(dataLeaf, lg.n, leafHalo);
    for (int k = 0; k < lg.n[2]; ++k)
        for (int j = 0; j < lg.n[1]; ++j)
            for (int i = 0; i < lg.n[0]; ++i)
                if (dataLeaf[lg.index(i, j, k)]) topo.touchLeaf(i * 8, j * 8, k * 8);
    std::vector<std::uint8_t> maskBuffer = topo.finish();
    // The leaf order of the NanoVDB grid decides brick numbers.
    std::vector<std::int32_t> leafIndex(lg.count(), -1);
    std::size_t leafCount = 0;
    {
        nanovdb::HostBuffer buf = nanovdb::HostBuffer::create(maskBuffer.size());
        std::copy(maskBuffer.begin(), maskBuffer.end(), buf.data());
        nanovdb::GridHandle<nanovdb::HostBuffer> h(std::move(buf));
        const auto* g = h.grid<nanovdb::ValueMask>();
        const auto* leaves = g->tree().getFirstLeaf();
        leafCount = g->tree().nodeCount(0);
        for (std::size_t i = 0; i < leafCount; ++i) {
            nanovdb::Coord o = leaves[i].origin();
            leafIndex[lg.index(o[0] / 8, o[1] / 8, o[2] / 8)] = std::int32_t(i);
        }
    }
    st.maskSeconds += since(tm);

    // ---- pass 2: bricks for every leaf of the topology, derived run by run and compressed where derived.
    PvbWriter writer(outPath, leafCount);
    SlabReader reader2(openV, opts, st, capacity);
    auto rowHasBricks = [&](int r) {
        for (int lj = 0; lj < lg.n[1]; ++lj)
            for (int li = 0; li < lg.n[0]; ++li)
                if (leafIndex[lg.index(li, lj, r)] >= 0) return true;
        return false;
    };
    for (int r = 0; r < rows; ++r) {
        const int own0 = r * kLeafDim, nodeEnd = std::min(n[2], own0 + kLeafDim + 1);
        std::vector<BrickRun> runs;
        for (int lj = 0; lj < lg.n[1]; ++lj)
            for (int li = 0; li < lg.n[0];) {
                if (leafIndex[lg.index(li, lj, r)] < 0) {
                    ++li;
                    continue;
                }
                int end = li;
                while (end < lg.n[0] && end - li < kMaxRun && leafIndex[lg.index(end, lj, r)] >= 0) ++end;
                runs.push_back({lj, li, end});
                li = end;
            }
        if (runs.empty()) {
            bar.add(1);
            continue;
        }
        int z0, z1;
        vPlanes(own0, nodeEnd, n[2], kind, z0, z1);
        reader2.slide(z0, z1);
        for (int next = r + 1; next < rows; ++next)
            if (rowHasBricks(next)) {
                vPlanes(next * kLeafDim, std::min(n[2], next * kLeafDim + kLeafDim + 1), n[2], kind, z0, z1);
                reader2.prefetch(z0, z1);
                break;
            }
        auto t = Clock::now();
        const FieldBox vbox = reader2.v().box();
        const FieldBox userBox = reader2.w() ? reader2.w()->box() : FieldBox{};
        tbb::combinable<double> deriveTime([] { return 0.0; }), compressTime([] { return 0.0; });
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, runs.size(), 1), [&](const tbb::blocked_range<std::size_t>& rr) {
            thread_local RunDeriver deriver;
            thread_local Brick b;
            for (std::size_t ri = rr.begin(); ri != rr.end(); ++ri) {
                auto td = Clock::now();
                const BrickRun& run = runs[ri];
                deriver.derive(vbox, reader2.w() ? &userBox : nullptr, kind, L.spacing, run, own0);
                for (int li = run.li0; li < run.li1; ++li) {
                    deriver.fill(vbox, li, b);
                    auto tc = Clock::now();
                    deriveTime.local() += std::chrono::duration<double>(tc - td).count();
                    writer.writeBrick(std::size_t(leafIndex[lg.index(li, run.lj, r)]), encodeBrick(b, opts.zstdLevel));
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

    double sv = 0, sw = 0;
    for (int k = 0; k < n[2]; ++k) {
        sv += sumV[std::size_t(k)];
        sw += sumW[std::size_t(k)];
    }
    sv = std::sqrt(sv / double(L.nodeCount()));
    sw = std::sqrt(sw / double(L.nodeCount()));
    PvbInfo info;
    info.lattice = L;
    info.wKind = kind == WChoice::Acceleration ? 0 : (kind == WChoice::Jerk ? 1 : 2);
    info.radius = radius;
    info.wander = wander;
    info.fScale = (sv > 0 && sw > 0) ? sv * sw : 1.0;
    float cm = contextMax.combine([](float x, float y) { return std::max(x, y); });
    info.contextMax = cm > 0 ? cm : 1.0;
    info.provenance = opts.provenance + "w: " + opts.w.name() + "\nradius: " + std::to_string(radius) +
                      "\npvcast: " + PV_VERSION + "\n";
    const std::uint64_t activeCells = maskStream.activeCells();
    writer.finish(info, maskBuffer, activeCells);

    st.leaves = leafCount;
    st.activeLeaves = activeLeaves;
    st.totalLeaves = lg.count();
    st.activeCells = activeCells;
    st.activeFraction = double(activeCells) / double(cellCount);
    st.rawBytes = std::uint64_t(leafCount) * kBrickFloats * sizeof(float);
    st.totalSeconds = since(start);
    return st;
}

}  // namespace pv
