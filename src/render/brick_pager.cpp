// Paging decisions and brick decoding for out-of-core frames; the backends move the bytes.
#include "render/brick_pager.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/clock.h"
#include "core/error.h"
#include "core/json.h"
#include "container/pvb_file.h"
#include "shaders/shared/bindings.h"

namespace pv {

Json PagingStats::json() const {
    Json j;
    j["paged"] = paged;
    j["slots"] = slots;
    j["leaves"] = leaves;
    j["passes"] = passes;
    j["ray_runs"] = rayRuns;
    j["bricks_requested"] = requested;
    j["bricks_loaded"] = loaded;
    j["bricks_distinct"] = distinct;
    j["reload_factor"] = jsonNumber(reloadFactor(), "%.4f");
    j["cache_hits"] = cacheHits;
    j["bytes_decoded"] = bytesDecoded;
    j["bytes_uploaded"] = bytesUploaded;
    j["decode_seconds"] = jsonNumber(decodeSeconds, "%.6f");
    j["upload_seconds"] = jsonNumber(uploadSeconds, "%.6f");
    j["dispatch_seconds"] = jsonNumber(dispatchSeconds, "%.6f");
    return j;
}

std::size_t bricksPerSample(double wander, const Lattice& L) {
    std::size_t n = 1;
    for (int a = 0; a < 3; ++a) {
        // A span of 2 * wander / spacing cells (plus the seed's own cell) straddles at most this many leaves.
        double cells = 2 * wander / L.spacing[a] + 1;
        std::size_t leaves = std::size_t(std::ceil(cells / kLeafDim)) + 1;
        std::size_t cap = std::size_t((std::max(L.dims[a] - 1, 1) + kLeafDim - 1) / kLeafDim);
        n *= std::min(leaves, cap);
    }
    return n;
}

std::size_t minPoolSlots(double wander, const Lattice& L) {
    const std::size_t n = bricksPerSample(wander, L);
    return n <= PV_EAGER_LEAVES ? n : 16;
}

BrickPager::BrickPager(const PvbFile& file, std::size_t slots, std::uint64_t hostCacheBytes)
    : file_(file),
      pageTable_(file.leafCount(), -1),
      slotLeaf_(slots, -1),
      loadedPass_(slots, 0),
      everLoaded_(file.leafCount(), false),
      cache_(hostCacheBytes) {
    if (slots == 0) throw Error("the brick pool has no slots");
    stats_.slots = slots;
    stats_.leaves = file.leafCount();
}

void BrickPager::beginFrame() {
    PagingStats fresh;
    fresh.slots = stats_.slots;
    fresh.leaves = stats_.leaves;
    stats_ = fresh;
    std::fill(everLoaded_.begin(), everLoaded_.end(), false);
}

std::vector<BrickPager::Load> BrickPager::plan(std::vector<BrickRequest> requests, const std::vector<std::uint32_t>& usage,
                                               std::uint32_t pass) {
    const std::size_t n = slotLeaf_.size();
    if (usage.size() != n) throw Error("internal: usage marks for " + std::to_string(usage.size()) + " of " + std::to_string(n) + " slots");
    // Nearest first; ties by leaf keep the plan independent of the order rays happened to record requests.
    std::sort(requests.begin(), requests.end(), [](const BrickRequest& a, const BrickRequest& b) {
        return a.key != b.key ? a.key < b.key : a.leaf < b.leaf;
    });
    std::vector<bool> pinned(n, false);
    std::vector<std::uint32_t> wanted;
    std::size_t taken = 0;  // pinned slots plus bricks to load
    for (const BrickRequest& r : requests) {
        if (r.leaf >= pageTable_.size()) throw Error("internal: request for brick " + std::to_string(r.leaf));
        std::int32_t s = pageTable_[r.leaf];
        if (s >= 0 && pinned[std::size_t(s)]) continue;
        if (taken == n) break;
        ++taken;
        if (s >= 0) pinned[std::size_t(s)] = true;
        else wanted.push_back(r.leaf);
    }
    stats_.requested += wanted.size();
    // Waiting rays always request a missing brick; when none of them fits beside the pinned ones, the nearest
    // sample's bricks exceed the pool, and every later pass would repeat this one.
    if (!requests.empty() && wanted.empty())
        throw Error("the brick pool of " + std::to_string(n) + " slots cannot hold the bricks one sample needs; "
                    "raise --vram-budget");
    // Victims: free slots, then unpinned slots by oldest use (a slot's load counts as a use).
    std::vector<std::uint32_t> order;
    order.reserve(n);
    for (std::uint32_t s = 0; s < n; ++s)
        if (!pinned[s]) order.push_back(s);
    auto lastUse = [&](std::uint32_t s) -> std::int64_t {
        if (slotLeaf_[s] < 0) return -1;
        return std::max<std::int64_t>(usage[s], loadedPass_[s]);
    };
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return lastUse(a) < lastUse(b); });

    std::vector<Load> loads;
    loads.reserve(wanted.size());
    for (std::size_t i = 0; i < wanted.size(); ++i) {
        std::uint32_t s = order[i];
        if (slotLeaf_[s] >= 0) pageTable_[std::size_t(slotLeaf_[s])] = -1;
        slotLeaf_[s] = wanted[i];
        pageTable_[wanted[i]] = std::int32_t(s);
        loadedPass_[s] = pass;
        if (!everLoaded_[wanted[i]]) {
            everLoaded_[wanted[i]] = true;
            ++stats_.distinct;
        }
        loads.push_back(Load{s, wanted[i]});
    }
    stats_.loaded += loads.size();
    return loads;
}

std::vector<BrickPager::Load> BrickPager::planPass(const std::vector<std::uint32_t>& keys,
                                                   const std::vector<std::uint32_t>& usage, std::uint32_t pass,
                                                   std::uint64_t waiting) {
    if (keys.size() != pageTable_.size()) throw Error("internal: request keys for " + std::to_string(keys.size()) + " leaves");
    std::vector<BrickRequest> requests;
    for (std::uint32_t leaf = 0; leaf < keys.size(); ++leaf)
        if (keys[leaf] != kNoRequest) requests.push_back(BrickRequest{keys[leaf], leaf});
    if (requests.empty()) throw Error("internal: " + std::to_string(waiting) + " rays wait without requesting a brick");
    return plan(std::move(requests), usage, pass);
}

void BrickPager::fetch(const std::vector<Load>& loads, const std::function<float*(std::size_t)>& dst) {
    auto start = Clock::now();
    std::vector<std::size_t> misses;
    for (std::size_t i = 0; i < loads.size(); ++i) {
        if (const float* b = cache_.find(loads[i].leaf)) {
            std::copy(b, b + kBrickFloats, dst(i));
            ++stats_.cacheHits;
        } else {
            misses.push_back(i);
        }
    }
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, misses.size()), [&](const tbb::blocked_range<std::size_t>& r) {
        Brick b;
        for (std::size_t m = r.begin(); m != r.end(); ++m) {
            std::size_t i = misses[m];
            file_.readBrick(loads[i].leaf, b);
            std::copy(b.data.begin(), b.data.end(), dst(i));
        }
    });
    for (std::size_t i : misses) cache_.insert(loads[i].leaf, dst(i));
    stats_.bytesDecoded += std::uint64_t(misses.size()) * kBrickFloats * sizeof(float);
    stats_.decodeSeconds += since(start);
}

}  // namespace pv
