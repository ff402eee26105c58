// Where a FrameRenderer's container frames run, the CPU or a Vulkan device, behind one interface chosen once.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/kernel.h"
#include "render/frame_renderer.h"
#include "render/image.h"
#include "render/pixel_subset.h"

namespace pv {

class BrickPager;
class PvbFile;

// Each backend keeps what it made resident (decoded bricks or an uploaded pool, a paged pool) until drop().
class FrameBackend {
public:
    virtual ~FrameBackend() = default;
    virtual const char* name() const = 0;  // "cpu" or "vulkan"
    virtual std::string deviceName() const = 0;
    virtual std::string driverName() const = 0;
    virtual std::uint64_t bytesUploaded() const = 0;
    virtual std::vector<std::string> validationMessages() const = 0;
    // Whether dense input must become a container first (a device renders bricks only; the CPU renders fields).
    virtual bool needsContainer() const = 0;
    // The memory budget without --vram-budget: the device heap less a quarter, or half the host's memory.
    virtual std::uint64_t defaultBudget() const = 0;

    // In core: makes every brick of `c` resident unless they already are; true when it loaded them now.
    virtual bool loadAll(const PvbFile& c) = 0;
    virtual Image render(const pvk::pv_grid& g, const pvk::pv_render_params& p, RenderStats* work,
                         const PixelSubset& sub) = 0;
    // Out of core: readies a pool of `slots` bricks of `c` with the topology (once after drop()), then renders
    // frames through it, `pager` deciding what it holds.
    virtual void preparePaged(const PvbFile& c, std::size_t slots) = 0;
    virtual Image renderPaged(const pvk::pv_grid& g, const pvk::pv_render_params& p, BrickPager& pager, RenderStats* work,
                              const PixelSubset& sub) = 0;
    // Forgets what is resident: another plan, or another container.
    virtual void drop() = 0;
};

// The TBB backend over decoded bricks (SparseSource) or a host brick pool (CpuBrickPool).
std::unique_ptr<FrameBackend> makeCpuBackend(const RendererOptions& o);
// A VulkanRenderer on o.device (render.comp), its log lines through o.log.
std::unique_ptr<FrameBackend> makeVulkanBackend(const RendererOptions& o);

}  // namespace pv
