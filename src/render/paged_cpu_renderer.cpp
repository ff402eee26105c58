// The CPU side of the out-of-core pass loop: a host brick pool, its FieldSource, and passes over TBB workers.
#include "render/paged_cpu_renderer.h"

#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstring>

#include "container/brick_codec.h"
#include "container/pvb_file.h"
#include "container/sparse_source.h"
#include "core/error.h"
#include "core/progress.h"
#include "render/memory_budget.h"
#include "render/paged_frame.h"

namespace pv {

// What every ray of a pass reads and records: the host writes it only between passes.
struct CpuBrickPool::State {
    const PvbFile& file;
    pnanovdb_buf_t topo;
    std::vector<float> pool;
    const std::int32_t* pageTable = nullptr;
    std::unique_ptr<std::atomic<std::uint32_t>[]> requests;  // per leaf: smallest key this pass
    std::unique_ptr<std::atomic<std::uint32_t>[]> usage;     // per slot: last pass that read it
    std::size_t leaves, slots;
    std::uint32_t pass = 0;

    State(const PvbFile& f, std::size_t n)
        : file(f), topo(maskBuffer(f)), pool(n * std::size_t(kBrickFloats)), leaves(f.leafCount()), slots(n) {
        requests = std::make_unique<std::atomic<std::uint32_t>[]>(leaves);
        usage = std::make_unique<std::atomic<std::uint32_t>[]>(slots);
        for (std::size_t i = 0; i < slots; ++i) usage[i].store(0, std::memory_order_relaxed);
    }

    void request(int leaf, float key) {
        // Non-negative floats order like their bit patterns, as in render.comp's atomicMin.
        float k = key > 0.f ? key : 0.f;
        std::uint32_t bits;
        std::memcpy(&bits, &k, sizeof bits);
        std::atomic<std::uint32_t>& r = requests[std::size_t(leaf)];
        std::uint32_t cur = r.load(std::memory_order_relaxed);
        while (bits < cur && !r.compare_exchange_weak(cur, bits, std::memory_order_relaxed)) {
        }
    }
};

namespace {

using State = CpuBrickPool::State;

// The kernel's view of the pool for one worker: the residency logic is the shader's (shaders/pv_paging.h), over
// this worker's own bookkeeping, as each shader invocation has its own.
class PagedView final : public pvk::FieldSource {
public:
    explicit PagedView(State& s) : s_(s), track_(pvk::pv_track_begin()) {}

    pvk::pv_cell cell(const pvk::ivec3& c) const override {
        const float* b = brick(c);
        if (b) return cellFromBrick(b, c);
        pvk::pv_cell r;
        r.ok = 0;
        return r;
    }
    int mask(const pvk::ivec3& c) const override {
        int leaf, on;
        pvk::pv_topo_lookup(s_.topo, c, leaf, on);
        return on;
    }
    pvk::pv_scalar_cell scalars(const pvk::ivec3& c) const override { return scalarsFromBrick(brick(c), c); }
    int probe(const pvk::ivec3& c, int& on, int& node) const override {
        int leaf;
        return pvk::pv_topo_find(s_.topo, c, leaf, node, on);
    }
    int nodeBit(int node, const pvk::ivec3& c) const override { return pvk::pv_topo_leaf_bit(s_.topo, node, c); }
    int require(pvk::ivec3 lo, pvk::ivec3 hi, float key) const override {
        return pvk::pv_track_require(this, track_, lo, hi, key);
    }
    int takeMiss() const override { return pvk::pv_track_take_miss(this, track_); }

    int pageLeaf(const pvk::ivec3& c, int& slot) const override {
        int leaf, on;
        pvk::pv_topo_lookup(s_.topo, c, leaf, on);
        slot = leaf < 0 ? -1 : s_.pageTable[leaf];
        return leaf;
    }
    void pageRequest(int leaf, float key) const override { s_.request(leaf, key); }
    void pageMark(int slot) const override { s_.usage[std::size_t(slot)].store(s_.pass, std::memory_order_relaxed); }

private:
    const float* brick(pvk::ivec3 c) const {
        const int slot = pvk::pv_track_slot(this, track_, c);
        return slot < 0 ? nullptr : s_.pool.data() + std::size_t(slot) * kBrickFloats;
    }

    State& s_;
    mutable pvk::pv_page_track track_;
};

// Passes over TBB workers; the waiting list and the rays' saved states live on the host.
class CpuPasses final : public PagedPasses {
public:
    CpuPasses(State& s, const pvk::pv_grid& g, const pvk::pv_render_params& p, const PixelSubset& sub)
        : s_(s), grid_(g), p_(p), sub_(sub), width_(std::size_t(sub.width(p.width))) {}

    PassResult runPass(int y0, int rows, std::uint32_t pass, bool resume, Image& img) override {
        const std::size_t first = std::size_t(y0) * width_;
        const std::size_t band = std::size_t(rows) * width_;
        if (!resume) {
            state_.assign(band, pvk::pv_ray_begin());
            still_.assign(band, 0);
            waiting_.resize(band);
            for (std::size_t i = 0; i < band; ++i) waiting_[i] = std::uint32_t(i);
        }
        for (std::size_t i = 0; i < s_.leaves; ++i) s_.requests[i].store(kNoRequest, std::memory_order_relaxed);
        s_.pass = pass;
        tbb::combinable<RenderStats> partial;
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, waiting_.size(), 256), [&](const tbb::blocked_range<std::size_t>& r) {
            PagedView view(s_);
            pvk::pv_ray_stats rs;
            rs.samples = rs.seeds = rs.hits = 0;
            for (std::size_t w = r.begin(); w != r.end(); ++w) {
                const std::uint32_t i = waiting_[w];
                const std::size_t pixel = first + i;  // in the subset's grid
                const int x = int(pixel % width_), y = int(pixel / width_);
                const pvk::vec3 d = pvk::pv_camera_ray(p_, sub_.x + x * sub_.stride, sub_.y + y * sub_.stride);
                const int done = pvk::pv_trace_run(&view, grid_, p_, p_.cam_pos, d, state_[i], rs);
                still_[i] = done ? 0 : 1;
                if (!done) continue;
                pvk::pv_pixel px = pvk::pv_ray_pixel(p_, state_[i], d);
                img.set(pixel, px.rgba, px.cls, px.depth);
            }
            RenderStats& acc = partial.local();
            acc.samples += std::uint64_t(rs.samples);
            acc.seeds += std::uint64_t(rs.seeds);
            acc.hits += std::uint64_t(rs.hits);
        });
        PassResult out;
        out.ran = waiting_.size();
        partial.combine_each([&](const RenderStats& s) {
            out.work.samples += s.samples;
            out.work.seeds += s.seeds;
            out.work.hits += s.hits;
        });
        std::size_t kept = 0;
        for (std::uint32_t i : waiting_)
            if (still_[i]) waiting_[kept++] = i;
        waiting_.resize(kept);
        out.waiting = kept;
        return out;
    }

    void readRequests(std::vector<std::uint32_t>& keys, std::vector<std::uint32_t>& usage) override {
        keys.resize(s_.leaves);
        usage.resize(s_.slots);
        for (std::size_t leaf = 0; leaf < s_.leaves; ++leaf) keys[leaf] = s_.requests[leaf].load(std::memory_order_relaxed);
        for (std::size_t s = 0; s < s_.slots; ++s) usage[s] = s_.usage[s].load(std::memory_order_relaxed);
    }

    void load(const std::vector<BrickPager::Load>& loads, BrickPager& pager) override {
        // The pool is host memory here: bricks decode straight into their slots.
        pager.fetch(loads, [&](std::size_t i) { return s_.pool.data() + std::size_t(loads[i].slot) * kBrickFloats; });
        pager.stats().bytesUploaded += std::uint64_t(loads.size()) * kBrickFloats * sizeof(float);
        s_.pageTable = pager.pageTable().data();
    }

private:
    State& s_;
    const pvk::pv_grid& grid_;
    const pvk::pv_render_params& p_;
    PixelSubset sub_;
    std::size_t width_;  // of the subset's grid
    std::vector<pvk::pv_ray_state> state_;
    std::vector<std::uint32_t> waiting_;
    std::vector<std::uint8_t> still_;
};

}  // namespace

CpuBrickPool::CpuBrickPool(const PvbFile& file, std::size_t slots) : state_(std::make_unique<State>(file, slots)) {}
CpuBrickPool::~CpuBrickPool() = default;

Image CpuBrickPool::render(const pvk::pv_grid& grid, const pvk::pv_render_params& p, BrickPager& pager, RenderStats* stats,
                           bool progress, const std::function<void(const std::string&)>& log, const PixelSubset& sub) {
    State& s = *state_;
    if (&pager.file() != &s.file || pager.slots() != s.slots) throw Error("internal: the pager belongs to another pool");
    checkSubset(sub);
    s.pageTable = pager.pageTable().data();
    CpuPasses passes(s, grid, p, sub);
    const int w = sub.width(p.width), h = sub.height(p.height);
    Progress bar("render", std::size_t(w) * std::size_t(h), progress);
    // Row bands, as on the device: ray states exist for one band at a time, so they fit the budget's overhead.
    return renderPagedFrame(passes, pager, w, h, bandRows(w, h), stats, &bar, log);
}

Image renderCpuPaged(const PvbFile& file, const pvk::pv_grid& grid, const pvk::pv_render_params& p, BrickPager& pager,
                     RenderStats* stats, bool progress) {
    for (std::int32_t slot : pager.pageTable())
        if (slot >= 0) throw Error("internal: renderCpuPaged needs a pager with nothing resident (keep a CpuBrickPool instead)");
    CpuBrickPool pool(file, pager.slots());
    return pool.render(grid, p, pager, stats, progress);
}

}  // namespace pv
