// Out-of-core rendering on the CPU: the Vulkan backend's paging scheme (pool, page table, requests, passes)
// over host memory, so both backends share one pager and every machine can test it.
#pragma once
#include <atomic>
#include <memory>
#include <vector>

#include "core/kernel.h"
#include "render/brick_pager.h"
#include "render/image.h"
#include "render/pixel_subset.h"

namespace pv {

class PvbFile;

// A pool of bricks in host memory with its request keys and usage marks: what the device holds for Vulkan.
// It lives as long as the pager that fills it, so a second frame finds the first frame's bricks resident.
class CpuBrickPool {
public:
    CpuBrickPool(const PvbFile& file, std::size_t slots);
    ~CpuBrickPool();

    // Renders a frame: rays that need absent bricks suspend, `pager` (made for this pool's file and slot count)
    // loads what they asked for, and they resume, until none waits. The image equals the in-core CPU render's
    // byte for byte; pager.stats() gets passes, loads and times. With a subset, renders its pixels as an image of
    // the subset's grid.
    Image render(const pvk::pv_grid& grid, const pvk::pv_render_params& p, BrickPager& pager, RenderStats* stats = nullptr,
                 bool progress = false, const std::function<void(const std::string&)>& log = {},
                 const PixelSubset& subset = {});

    struct State;

private:
    std::unique_ptr<State> state_;
};

// One frame through a fresh pool: for a pager with nothing resident yet (throws otherwise).
Image renderCpuPaged(const PvbFile& file, const pvk::pv_grid& grid, const pvk::pv_render_params& p, BrickPager& pager,
                     RenderStats* stats = nullptr, bool progress = false);

}  // namespace pv
