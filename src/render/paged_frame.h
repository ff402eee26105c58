// The one out-of-core frame loop of both backends: per row band, passes until no ray waits, bricks paged in between.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/kernel.h"
#include "render/brick_pager.h"
#include "render/image.h"

namespace pv {

class Progress;

// What one pass over a band did.
struct PassResult {
    std::uint64_t ran = 0;      // rays run
    std::uint64_t waiting = 0;  // of them, suspended for an absent brick
    RenderStats work;           // samples, seeds and hits of the pass
};

// The backend's side of the loop: where rays run and where the pool lives. The loop, the pager's decisions
// and the accounting are the same for the CPU (render/paged_cpu_renderer.cpp) and Vulkan (render/vk_paged.cpp).
class PagedPasses {
public:
    virtual ~PagedPasses() = default;
    // Runs pass `pass` (the usage marks' clock) over image rows [y0, y0 + rows): every ray of the band when
    // resume is false, else only the rays the band's previous pass left waiting. Request keys start empty.
    // A backend may store finished rays' pixels in `img` now or in endBand.
    virtual PassResult runPass(int y0, int rows, std::uint32_t pass, bool resume, Image& img) = 0;
    // The pass's request key per leaf (kNoRequest = none) and usage mark per slot.
    virtual void readRequests(std::vector<std::uint32_t>& keys, std::vector<std::uint32_t>& usage) = 0;
    // Decodes the planned bricks into their pool slots (pager.fetch) and publishes pager.pageTable().
    virtual void load(const std::vector<BrickPager::Load>& loads, BrickPager& pager) = 0;
    // Stores the band's pixels, for backends that keep them until the band is done.
    virtual void endBand(int y0, int rows, Image& img) {}
};

// Renders one frame through `passes` with `pager` deciding residency, in bands of `rowsPerBand` rows of an image of
// width x height pixels: the frame's, or a pixel subset's grid (render/pixel_subset.h). The bands run top to bottom
// or bottom to top, as pager.nextBandsUpward() says.
// pager.stats() accumulates passes, loads and times; `stats` gets the frame's counters and wall time.
// `log` (may be null) gets one line per pass.
Image renderPagedFrame(PagedPasses& passes, BrickPager& pager, int width, int height, int rowsPerBand, RenderStats* stats,
                       Progress* progress, const std::function<void(const std::string&)>& log);

}  // namespace pv
