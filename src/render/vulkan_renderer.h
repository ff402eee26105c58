// The Vulkan compute backend: uploads topology, page table and brick pool once, then renders with render.comp.
#pragma once
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/kernel.h"
#include "render/image.h"
#include "render/pixel_subset.h"

namespace pv {

class PvbFile;
class BrickPager;

struct VulkanOptions {
    std::string device;       // "" = default (discrete, else integrated, else any), or an index, or a name substring
    bool validation = false;  // VK_LAYER_KHRONOS_validation; its warnings and errors land in validationMessages()
    std::function<void(const std::string&)> log;  // --verbose lines; null keeps the renderer silent
    int bandRows = 0;  // image rows per submit (rounded up to the workgroup height); 0 = automatic
    bool forceStaging = false;  // tests: upload and read back through staging copies even where memory is mappable
    bool forcePoolAddress = false;  // tests: read bricks through the pool's device address, the large-pool path
};

class VulkanRenderer {
public:
    explicit VulkanRenderer(const VulkanOptions& o);
    ~VulkanRenderer();
    VulkanRenderer(const VulkanRenderer&) = delete;
    VulkanRenderer& operator=(const VulkanRenderer&) = delete;

    std::string deviceName() const;
    std::string driverName() const;  // "llvmpipe, Mesa 22.3.6 (LLVM 15.0.6)": driverName and driverInfo

    // Uploads the topology (mask grid bytes), the page table (pool slot per leaf, -1 = absent) and the brick
    // pool (kBrickFloats floats per slot). Replaces earlier data; throws pv::Error on inconsistent input.
    void upload(const std::vector<std::uint8_t>& maskGrid, const std::vector<std::int32_t>& pageTable, const float* pool,
                std::size_t poolFloats);

    // Renders one frame with the uploaded data; stats get the counters and seconds = dispatch wall time. With a
    // subset, renders its pixels as an image of the subset's grid (render/pixel_subset.h).
    Image render(const pvk::pv_grid& grid, const pvk::pv_render_params& params, RenderStats* stats = nullptr,
                 const PixelSubset& subset = {});

    // Out-of-core: uploads the topology and allocates a pool of `slots` bricks with none resident yet.
    void uploadPaged(const std::vector<std::uint8_t>& maskGrid, std::size_t slots);
    // Renders an out-of-core frame in passes (render/vk_paged.cpp): rays needing absent bricks suspend, `pager`
    // picks what to load, and the suspended rays resume, until none waits. Stats and pager.stats() get the
    // counters and times; the image equals the in-core render's byte for byte.
    Image renderPaged(const pvk::pv_grid& grid, const pvk::pv_render_params& params, BrickPager& pager,
                      RenderStats* stats = nullptr, const PixelSubset& subset = {});

    // The largest device-local memory heap: what the default --vram-budget is taken from.
    std::uint64_t deviceHeapBytes() const;

    // Bytes copied to the device so far by upload, uploadPaged and the out-of-core passes' brick loads.
    std::uint64_t bytesUploaded() const;

    // Validation warnings and errors so far (empty without validation).
    std::vector<std::string> validationMessages() const;

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
};

// One line per physical device: "0: llvmpipe (LLVM 15.0.6, 256 bits) [cpu, llvmpipe, Mesa 22.3.6 (LLVM 15.0.6)]".
std::vector<std::string> listVulkanDevices();

// Whether the default device can be opened; `why` gets the reason when not (tests skip on false).
bool vulkanAvailable(std::string* why = nullptr);

// As vulkanAvailable, but false when the default device is a CPU implementation (lavapipe): there the Vulkan
// path renders several times slower than the CPU backend, so an automatic backend choice should skip it.
bool vulkanGpuAvailable(std::string* why = nullptr);

// Decodes every brick of the container (in parallel) into a pool with slot = leaf and uploads it with the mask
// grid and an identity page table: the in-core path, for containers whose bricks fit in device memory.
void uploadContainer(VulkanRenderer& r, const PvbFile& file);

}  // namespace pv
