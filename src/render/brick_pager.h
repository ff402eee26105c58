// Out-of-core brick paging shared by both backends: the page table, a fixed pool of slots, front-to-back
// request service with LRU eviction by usage marks, and bounded host-side decoding.
#pragma once
#include <cstdint>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "container/brick_cache.h"
#include "container/halo.h"
#include "core/kernel.h"
#include "core/grid.h"

namespace pv {

class PvbFile;

// What --verbose and --stats-json report about a paged frame.
struct PagingStats {
    bool paged = false;             // false: every brick fitted and was loaded once (in-core)
    std::size_t slots = 0;          // pool slots
    std::size_t leaves = 0;         // bricks in the container
    int passes = 0;                 // dispatches of the ray loop
    std::uint64_t rayRuns = 0;      // rays run, summed over passes: a resumed pass runs only the waiting ones
    std::uint64_t requested = 0;    // brick requests served or deferred, summed over passes
    std::uint64_t loaded = 0;       // bricks copied into the pool
    std::uint64_t distinct = 0;     // different bricks loaded
    std::uint64_t cacheHits = 0;    // loads served by the host cache instead of the file
    std::uint64_t bytesDecoded = 0; // decoded brick bytes (zstd output)
    std::uint64_t bytesUploaded = 0;
    double decodeSeconds = 0, uploadSeconds = 0, dispatchSeconds = 0;
    double reloadFactor() const { return distinct ? double(loaded) / double(distinct) : 0.0; }
    nlohmann::ordered_json json() const;  // the --stats-json "paging" block (core/json.h has the whole type)
};

// The per-leaf request key that means "not requested this pass" (rays keep the smallest key per leaf).
constexpr std::uint32_t kNoRequest = 0xffffffffu;

// A ray's request for a leaf's brick; key orders service (the ray parameter of the sample that needs it).
struct BrickRequest {
    std::uint32_t key;
    std::uint32_t leaf;
};

// The largest number of bricks one sample can need at once: the leaves a Newton descent within `wander`
// (world units) of its seed may touch.
std::size_t bricksPerSample(double wander, const Lattice& L);

// The fewest pool slots a frame needs: a reach of at most PV_EAGER_LEAVES leaves is requested whole, so all of
// it must fit; a wider one is tracked lazily and needs only the leaves one descent actually reads, for which 16
// slots leave room (a descent of 10 Newton steps reads a few).
std::size_t minPoolSlots(double wander, const Lattice& L);

// The reach (world units) a frame's samples request bricks for: descentReach of its Newton parameters.
inline double sampleReach(const pvk::pv_render_params& p, const Lattice& L) {
    return descentReach(p.newton.max_wander, L, p.newton.cubic != 0);
}

class BrickPager {
public:
    // `slots` pool slots for `file`'s bricks; decoded bricks are kept in a host cache of `hostCacheBytes`.
    BrickPager(const PvbFile& file, std::size_t slots, std::uint64_t hostCacheBytes);

    std::size_t slots() const { return slotLeaf_.size(); }
    // Pool slot per leaf, -1 = not resident: what the backends' page tables hold.
    const std::vector<std::int32_t>& pageTable() const { return pageTable_; }

    struct Load {
        std::uint32_t slot, leaf;
    };
    // Serves a pass's requests (one per leaf) in key order. A sample that lacks a brick requests its whole
    // neighbourhood: the resident leaves among the requests are pinned for the next pass, not loaded, so
    // the nearest sample finds all its bricks then. New bricks evict the unpinned slots with the oldest usage
    // marks (usage[slot] = last pass that read it). Throws when not one missing brick fits.
    // `pass` is the number of the pass that made the requests, in the units of the usage marks. Updates the
    // page table and returns the bricks to copy into the pool.
    std::vector<Load> plan(std::vector<BrickRequest> requests, const std::vector<std::uint32_t>& usage, std::uint32_t pass);
    // plan() over a pass's per-leaf request keys as the rays left them (kNoRequest = none), after which
    // `waiting` rays are suspended; throws when they wait without having requested anything.
    std::vector<Load> planPass(const std::vector<std::uint32_t>& keys, const std::vector<std::uint32_t>& usage,
                               std::uint32_t pass, std::uint64_t waiting);

    // Decodes the bricks of `loads` (host cache first, then the file, in parallel) and hands brick i's
    // kBrickFloats floats to dst(i). Stats count the decode time.
    void fetch(const std::vector<Load>& loads, const std::function<float*(std::size_t)>& dst);

    // The number of the next pass, in the units of the usage marks and plan()'s `pass`: one clock for the pager's
    // whole life, since its page table (and the pool it mirrors) outlive a frame.
    std::uint32_t nextPass() { return ++clock_; }
    // Starts a frame's accounting: stats() then counts this frame only; what is resident stays resident.
    void beginFrame();
    // Whether the next frame runs its row bands bottom to top. Each frame runs them opposite to the one before, so
    // it starts among the bricks its predecessor read last, which the pool and the host cache still hold (the
    // passes of a progressive frame, or the same view again, need the same bricks). Rays do not depend on what is
    // resident, so the image is the same either way.
    bool nextBandsUpward() { return upward_ = !upward_; }

    PagingStats& stats() { return stats_; }
    const PvbFile& file() const { return file_; }

private:
    const PvbFile& file_;
    std::vector<std::int32_t> pageTable_;
    std::vector<std::int64_t> slotLeaf_;     // leaf per slot, -1 = free
    std::vector<std::uint32_t> loadedPass_;  // the plan() call that filled the slot
    std::vector<bool> everLoaded_;           // this frame
    std::uint32_t clock_ = 0;
    bool upward_ = true;  // the last frame's direction: the first frame runs top to bottom
    BrickCache cache_;
    PagingStats stats_;
};

}  // namespace pv
