// Streaming conversion to .pvb: pass 1 builds the PV mask slab by slab, pass 2 re-reads and writes the bricks.
#include "converter/convert.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>

#include "core/brick_codec.h"
#include "core/error.h"
#include "core/mask.h"
#include "core/progress.h"
#include "core/pvb_file.h"
#include "core/topology.h"
#include "render/render_options.h"

namespace pv {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Tiles of 8 x 8 leaves in x and y: small enough for two threads to share a slab evenly.
constexpr int kTileCells = 64;

// Copies the node box [lo, hi) of g (which starts at node zOffset in z) into a grid of its own.
Grid cropNodes(const Grid& g, const int lo[3], const int hi[3], int zOffset, const Lattice& whole) {
    Lattice L;
    for (int a = 0; a < 3; ++a) {
        L.dims[a] = hi[a] - lo[a];
        L.spacing[a] = whole.spacing[a];
        L.origin[a] = whole.origin[a] + lo[a] * whole.spacing[a];
    }
    Grid out(L, g.components);
    for (int k = lo[2]; k < hi[2]; ++k)
        for (int j = lo[1]; j < hi[1]; ++j) {
            const float* src = g.at(lo[0], j, k - zOffset);
            std::copy(src, src + std::size_t(hi[0] - lo[0]) * g.components, out.at(0, j - lo[1], k - lo[2]));
        }
    return out;
}

// One slab of full xy planes of v (and of a user w), nodes [z0, z1) of the lattice.
struct Slab {
    int z0 = 0, z1 = 0;
    Grid v, w;
};

class SlabReader {
public:
    SlabReader(const ReaderFactory& openV, const ConvertOptions& o, ConvertStats& st)
        : v_(openV()), opts_(o), stats_(st) {
        if (v_->components() != 3)
            throw Error("the input holds " + std::to_string(v_->components()) + " components per node; a velocity field needs 3");
        if (o.w.kind == WChoice::File) {
            w_ = o.openW();
            if (w_->components() != 3) throw Error("w file '" + o.w.path + "' must hold a 3-component field");
            if (!w_->lattice().sameAs(v_->lattice())) throw Error("w file '" + o.w.path + "' is not on the lattice of v");
        }
    }
    const Lattice& lattice() const { return v_->lattice(); }

    // Nodes [z0, z1), reusing what the previous slab already holds (slabs overlap by their halos).
    void read(int z0, int z1, Slab& s) {
        auto t = Clock::now();
        Lattice L = lattice();
        L.dims[2] = z1 - z0;
        L.origin[2] = lattice().origin[2] + z0 * lattice().spacing[2];
        Slab next;
        next.z0 = z0;
        next.z1 = z1;
        next.v = Grid(L, 3);
        if (w_) next.w = Grid(L, 3);
        std::size_t plane = std::size_t(L.dims[0]) * L.dims[1] * 3;
        int reuse0 = std::max(z0, s.z0), reuse1 = std::min(z1, s.z1);
        if (s.v.data.empty() || reuse0 >= reuse1) reuse0 = reuse1 = z0;
        for (int k = reuse0; k < reuse1; ++k) {
            std::copy_n(s.v.at(0, 0, k - s.z0), plane, next.v.at(0, 0, k - z0));
            if (w_) std::copy_n(s.w.at(0, 0, k - s.z0), plane, next.w.at(0, 0, k - z0));
        }
        int from = reuse1 > reuse0 ? reuse1 : z0;
        if (from < z1) {
            v_->readSlices(from, z1, next.v.at(0, 0, from - z0));
            if (w_) w_->readSlices(from, z1, next.w.at(0, 0, from - z0));
            stats_.inputBytes += std::uint64_t(z1 - from) * plane * sizeof(float) * (w_ ? 2 : 1);
            sanitize(next.v, from - z0, plane);
            if (w_) sanitize(next.w, from - z0, plane);
        }
        s = std::move(next);
        stats_.readSeconds += since(t);
    }

private:
    void sanitize(Grid& g, int k0, std::size_t plane) {
        std::uint64_t bad = 0;
        for (std::size_t i = std::size_t(k0) * plane; i < g.data.size(); ++i)
            if (!std::isfinite(g.data[i])) {
                ++bad;
                g.data[i] = 0.f;
            }
        nonFinite_ += bad;
        stats_.nonFinite = nonFinite_;
    }

    std::unique_ptr<VolumeReader> v_, w_;
    const ConvertOptions& opts_;
    ConvertStats& stats_;
    std::uint64_t nonFinite_ = 0;
};

// The derivative halo in nodes: a = Jv needs 2 (fourth-order stencils), b = (grad a) v needs 4.
int haloFor(const WChoice& w) { return w.kind == WChoice::Jerk ? 4 : 2; }

// Derived fields of one tile: the node box [lo, hi) plus its halo, clipped to the lattice.
struct TileFields {
    Grid v;
    Derived d;
    int lo[3];  // first node of the haloed box
};

TileFields deriveTile(const Slab& s, const Lattice& whole, const WChoice& w, const int lo[3], const int hi[3], int halo,
                      bool withSwirl) {
    TileFields t;
    int hlo[3], hhi[3];
    for (int a = 0; a < 2; ++a) {
        hlo[a] = std::max(0, lo[a] - halo);
        hhi[a] = std::min(whole.dims[a], hi[a] + halo);
    }
    hlo[2] = s.z0;
    hhi[2] = s.z1;
    t.v = cropNodes(s.v, hlo, hhi, s.z0, whole);
    Grid user;
    if (w.kind == WChoice::File) user = cropNodes(s.w, hlo, hhi, s.z0, whole);
    t.d = deriveLocal(t.v, w, w.kind == WChoice::File ? &user : nullptr, withSwirl);
    std::copy(hlo, hlo + 3, t.lo);
    return t;
}

struct LeafGrid {
    Dims n;  // leaves per axis
    std::size_t index(int i, int j, int k) const { return (std::size_t(k) * n[1] + j) * n[0] + i; }
    std::size_t count() const { return std::size_t(n[0]) * n[1] * n[2]; }
};

}  // namespace

ConvertStats convertToPvb(const ReaderFactory& openV, const std::string& outPath, const ConvertOptions& opts) {
    auto start = Clock::now();
    ConvertStats st;
    { AtomicFile probe(outPath); }  // fail before any work when the output cannot be written

    SlabReader reader1(openV, opts, st);
    const Lattice L = reader1.lattice();
    const Dims& n = L.dims;
    // The converter streams v and w but keeps a byte per cell; refuse lattices whose mask cannot be held.
    checkDims(n, 1);
    const Dims cells{n[0] - 1, n[1] - 1, n[2] - 1};
    // A byte per cell: the only full-size structure the converter holds (1 GiB at 1024^3).
    std::size_t cellCount = std::size_t(cells[0]) * cells[1] * cells[2];
    std::vector<std::uint8_t> mask(cellCount, 0);
    auto cellIndex = [&](int i, int j, int k) { return (std::size_t(k) * cells[1] + j) * cells[0] + i; };
    const int halo = haloFor(opts.w);
    const int rows = (cells[2] + kLeafDim - 1) / kLeafDim;
    const int tilesX = (cells[0] + kTileCells - 1) / kTileCells, tilesY = (cells[1] + kTileCells - 1) / kTileCells;
    std::vector<double> sumV(std::size_t(n[2]), 0.0), sumW(std::size_t(n[2]), 0.0);
    std::atomic<float> contextMax{0.f};
    Progress bar("convert", std::size_t(2 * rows), opts.progress);

    // Leaf row r owns cells [8r, 8r+8) and nodes [8r, 8r+8) (the last row also the last node plane); it needs
    // the nodes up to 8r+8 for its cells and `halo` more on each side for the derivatives.
    auto rowNodes = [&](int r, int& z0, int& z1, int& own0, int& own1) {
        own0 = r * kLeafDim;
        own1 = std::min(n[2], (r + 1) * kLeafDim + (r == rows - 1 ? 1 : 0));
        own1 = std::min(own1, std::min(n[2], own0 + kLeafDim + 1));
        z0 = std::max(0, own0 - halo);
        z1 = std::min(n[2], std::min(n[2] - 1, (r + 1) * kLeafDim) + 1 + halo);
    };

    // Tile (tx, ty) of a leaf row starting at node own0: its node box, one node past its cells in each axis.
    auto tileBox = [&](int tx, int ty, int own0, int lo[3], int hi[3]) {
        lo[0] = tx * kTileCells;
        lo[1] = ty * kTileCells;
        lo[2] = own0;
        hi[0] = std::min(n[0], lo[0] + kTileCells + 1);
        hi[1] = std::min(n[1], lo[1] + kTileCells + 1);
        hi[2] = std::min(n[2], own0 + kLeafDim + 1);
    };

    // ---- pass 1: face flags, raw cell mask, residual scale and context maximum.
    Slab slab;
    Grid planeW;
    for (int r = 0; r < rows; ++r) {
        int z0, z1, own0, own1;
        rowNodes(r, z0, z1, own0, own1);
        reader1.read(z0, z1, slab);
        auto t = Clock::now();
        int ownEnd = (r == rows - 1) ? n[2] : r * kLeafDim + kLeafDim;
        // w over the owned node planes, assembled from the tiles, so its slice sums run over whole planes.
        Lattice pl = L;
        pl.dims[2] = ownEnd - own0;
        planeW = Grid(pl, 3);
        std::mutex maxLock;
        tbb::parallel_for(tbb::blocked_range<int>(0, tilesX * tilesY), [&](const tbb::blocked_range<int>& tr) {
            for (int ti = tr.begin(); ti != tr.end(); ++ti) {
                int tx = ti % tilesX, ty = ti / tilesX, lo[3], hi[3];
                tileBox(tx, ty, own0, lo, hi);
                TileFields tf = deriveTile(slab, L, opts.w, lo, hi, halo, false);
                // The tile's own cells: faces of the core node box only, so every face is tested by one tile.
                int clo[3] = {lo[0] - tf.lo[0], lo[1] - tf.lo[1], lo[2] - tf.lo[2]};
                int chi[3] = {hi[0] - tf.lo[0], hi[1] - tf.lo[1], hi[2] - tf.lo[2]};
                FieldSet core;
                core.v = cropNodes(tf.v, clo, chi, 0, tf.v.lattice);
                core.w = cropNodes(tf.d.w, clo, chi, 0, tf.v.lattice);
                PvMask m = computeMask(core, 0.0);
                for (int k = 0; k < m.cells[2]; ++k)
                    for (int j = 0; j < m.cells[1]; ++j)
                        for (int i = 0; i < m.cells[0]; ++i)
                            if (m.at(i, j, k)) mask[cellIndex(lo[0] + i, lo[1] + j, lo[2] + k)] = 1;
                // Owned nodes of this tile: up to the next tile's first node, the lattice end for the last.
                int oxe = (tx == tilesX - 1) ? n[0] : lo[0] + kTileCells, oye = (ty == tilesY - 1) ? n[1] : lo[1] + kTileCells;
                float cmax = 0.f;
                for (int k = own0; k < ownEnd; ++k)
                    for (int j = lo[1]; j < oye; ++j)
                        for (int i = lo[0]; i < oxe; ++i) {
                            const float* w = tf.d.w.at(i - tf.lo[0], j - tf.lo[1], k - tf.lo[2]);
                            std::copy(w, w + 3, planeW.at(i, j, k - own0));
                            cmax = std::max(cmax, tf.d.context.at(i - tf.lo[0], j - tf.lo[1], k - tf.lo[2])[0]);
                        }
                std::lock_guard<std::mutex> lock(maxLock);
                contextMax = std::max(contextMax.load(), cmax);
            }
        });
        for (int k = own0; k < ownEnd; ++k) {
            sumV[std::size_t(k)] = sliceSumSquares(slab.v, k - slab.z0);
            sumW[std::size_t(k)] = sliceSumSquares(planeW, k - own0);
        }
        st.deriveSeconds += since(t);
        bar.add(1);
    }
    if (st.nonFinite > 0 && !opts.nanToZero)
        throw Error("the input contains " + std::to_string(st.nonFinite) + " NaN/Inf values; refusing (--nan zero replaces them by 0)");

    auto tm = Clock::now();
    double radius = opts.radius > 0 ? opts.radius : std::max({L.spacing[0], L.spacing[1], L.spacing[2]});
    Dims dil;
    for (int a = 0; a < 3; ++a) dil[a] = int(std::ceil(radius / L.spacing[a] - 1e-9));
    dilateBox(mask, cells, dil);
    // Halo leaves: every leaf a descent seeded in an active cell can wander into.
    double wander = newtonWander(radius, L);
    LeafGrid lg{{(cells[0] + 7) / 8, (cells[1] + 7) / 8, (cells[2] + 7) / 8}};
    std::vector<std::uint8_t> leafOn(lg.count(), 0);
    std::uint64_t activeCells = 0;
    for (int k = 0; k < cells[2]; ++k)
        for (int j = 0; j < cells[1]; ++j)
            for (int i = 0; i < cells[0]; ++i)
                if (mask[cellIndex(i, j, k)]) {
                    ++activeCells;
                    leafOn[lg.index(i / 8, j / 8, k / 8)] = 1;
                }
    std::uint64_t activeLeaves = 0;
    for (auto x : leafOn) activeLeaves += x;
    Dims leafHalo;
    for (int a = 0; a < 3; ++a) leafHalo[a] = (int(std::ceil(wander / L.spacing[a])) + 1 + 7) / 8;
    std::vector<std::uint8_t> dataLeaf = leafOn;
    dilateBox(dataLeaf, lg.n, leafHalo);

    TopologyBuilder topo(L);
    for (int k = 0; k < cells[2]; ++k)
        for (int j = 0; j < cells[1]; ++j)
            for (int i = 0; i < cells[0]; ++i)
                if (mask[cellIndex(i, j, k)]) topo.activate(i, j, k);
    for (int k = 0; k < lg.n[2]; ++k)
        for (int j = 0; j < lg.n[1]; ++j)
            for (int i = 0; i < lg.n[0]; ++i)
                if (dataLeaf[lg.index(i, j, k)]) topo.touchLeaf(i * 8, j * 8, k * 8);
    std::vector<std::uint8_t> maskBuffer = topo.finish();
    mask.clear();
    mask.shrink_to_fit();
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

    // ---- pass 2: bricks for every leaf of the topology.
    PvbWriter writer(outPath, leafCount);
    SlabReader reader2(openV, opts, st);
    Slab slab2;
    for (int r = 0; r < rows; ++r) {
        int z0, z1, own0, own1;
        rowNodes(r, z0, z1, own0, own1);
        bool any = false;
        for (int j = 0; j < lg.n[1] && !any; ++j)
            for (int i = 0; i < lg.n[0] && !any; ++i) any = leafIndex[lg.index(i, j, r)] >= 0;
        if (!any) {
            bar.add(1);
            continue;
        }
        reader2.read(z0, z1, slab2);
        auto t = Clock::now();
        std::atomic<double> compressTime{0};
        tbb::parallel_for(tbb::blocked_range<int>(0, tilesX * tilesY), [&](const tbb::blocked_range<int>& tr) {
            for (int ti = tr.begin(); ti != tr.end(); ++ti) {
                int tx = ti % tilesX, ty = ti / tilesX, lo[3], hi[3];
                tileBox(tx, ty, own0, lo, hi);
                bool tileAny = false;
                for (int lj = lo[1] / 8; lj < std::min(lg.n[1], (lo[1] + kTileCells) / 8) && !tileAny; ++lj)
                    for (int li = lo[0] / 8; li < std::min(lg.n[0], (lo[0] + kTileCells) / 8) && !tileAny; ++li)
                        tileAny = leafIndex[lg.index(li, lj, r)] >= 0;
                if (!tileAny) continue;
                TileFields tf = deriveTile(slab2, L, opts.w, lo, hi, halo, true);
                for (int lj = lo[1] / 8; lj < std::min(lg.n[1], (lo[1] + kTileCells) / 8); ++lj)
                    for (int li = lo[0] / 8; li < std::min(lg.n[0], (lo[0] + kTileCells) / 8); ++li) {
                        std::int32_t idx = leafIndex[lg.index(li, lj, r)];
                        if (idx < 0) continue;
                        Brick b;
                        for (int k = 0; k < kBrickDim; ++k)
                            for (int j = 0; j < kBrickDim; ++j)
                                for (int i = 0; i < kBrickDim; ++i) {
                                    int gi = li * 8 + i, gj = lj * 8 + j, gk = r * 8 + k;
                                    if (gi >= n[0] || gj >= n[1] || gk >= n[2]) continue;
                                    int q = Brick::node(i, j, k);
                                    int x = gi - tf.lo[0], y = gj - tf.lo[1], z = gk - tf.lo[2];
                                    const float* v = tf.v.at(x, y, z);
                                    const float* w = tf.d.w.at(x, y, z);
                                    for (int c = 0; c < 3; ++c) {
                                        b.channel(c)[q] = v[c];
                                        b.channel(3 + c)[q] = w[c];
                                    }
                                    b.channel(6)[q] = tf.d.context.at(x, y, z)[0];
                                    b.channel(7)[q] = tf.d.swirl.at(x, y, z)[0];
                                }
                        auto tc = Clock::now();
                        std::string frame = encodeBrick(b, opts.zstdLevel);
                        writer.writeBrick(std::size_t(idx), frame);
                        double dt = since(tc), cur = compressTime.load();
                        while (!compressTime.compare_exchange_weak(cur, cur + dt)) {}
                    }
            }
        });
        double total = since(t);
        st.compressSeconds += compressTime.load() / 2.0;  // summed over two workers: report wall-clock share
        st.deriveSeconds += total - compressTime.load() / 2.0;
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
    info.wKind = opts.w.kind == WChoice::Acceleration ? 0 : (opts.w.kind == WChoice::Jerk ? 1 : 2);
    info.radius = radius;
    info.wander = wander;
    info.fScale = (sv > 0 && sw > 0) ? sv * sw : 1.0;
    float cm = contextMax.load();
    info.contextMax = cm > 0 ? cm : 1.0;
    info.provenance = opts.provenance + "w: " + opts.w.name() + "\nradius: " + std::to_string(radius) +
                      "\npvcast: " + PV_VERSION + "\n";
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
