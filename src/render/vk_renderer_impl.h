// The Vulkan renderer's state, shared by vulkan_renderer.cpp (frames) and vk_upload.cpp (data upload).
#pragma once
#include "render/vk_buffer.h"
#include "render/vk_context.h"
#include "render/vk_pipeline.h"
#include "render/vulkan_renderer.h"
#include "shaders/shared/bindings.h"

namespace pv {

// The waiting-ray lists of an out-of-core pass (pv_frame.wait_*): a resumed pass runs `count` rays listed from
// entry `in`; every pass lists the rays it leaves waiting from entry `out`.
struct VulkanWaitLists {
    std::uint32_t count = 0, in = 0, out = 0;
};

struct VulkanRenderer::Impl {
    explicit Impl(const VulkanOptions& o);
    ~Impl();

    // The frame's pixel subset and the size of its grid (gridW x gridH): what the bands, pixel records and
    // waiting-ray lists count in. Set first in every frame.
    void setSubset(const pvk::pv_render_params& p, const PixelSubset& s);
    // Rows of the subset's grid per dispatch: a multiple of the workgroup height, small enough that a band neither
    // holds the queue for long nor overflows its 32-bit counters.
    int rowsPerBand(const pvk::pv_render_params& p) const;
    // Compiles the frame's pipeline variant if it is new, sizes the pixel buffer and rebinds the descriptor set if
    // a buffer changed: everything a frame needs before its timing starts.
    void prepareFrame(const pvk::pv_render_params& params);
    // Records, submits and waits for one band's dispatch (requests are reset first when paged); adds the
    // band's counters (PV_STAT_*) to `counters`.
    void dispatchBand(int y0, int rows, int width, std::uint64_t counters[PV_STAT_COUNT]);
    // The same for a resumed out-of-core pass: one invocation per waiting ray of the band.
    void dispatchWaiting(std::uint32_t rays, std::uint64_t counters[PV_STAT_COUNT]);
    // What both record: one dispatch of groupsX x groupsY workgroups from row group baseY.
    void dispatch(std::uint32_t baseY, std::uint32_t groupsX, std::uint32_t groupsY, std::uint64_t counters[PV_STAT_COUNT]);
    // The frame block for rows from y0 on; paged frames also carry their pass number and waiting-ray lists.
    void writeFrame(const pvk::pv_grid& grid, const pvk::pv_render_params& params, int y0, int pass,
                    VulkanWaitLists lists = {});
    // Reads the band's pixel records back into rows y0 .. y0 + rows - 1 of the (subset's) image.
    void readBand(const pvk::pv_render_params& params, int y0, int rows, Image& img) const;

    VulkanContext ctx;
    VulkanPipeline pipeline;
    VulkanBuffer mask, pages, pool;  // set by upload() or uploadPaged()
    VulkanBuffer poolStub;           // what poolView shows when the pool exceeds maxTexelBufferElements
    VulkanTexelView maskView;        // mask as R32_UINT texels (declared after the buffers: destroyed before them)
    VulkanTexelView poolView;        // pool (or poolStub) as R32_SFLOAT texels
    bool poolTexels = false;                 // render.comp reads bricks through poolView (else the device address)
    bool forcePoolAddress = false;           // VulkanOptions::forcePoolAddress
    VulkanBuffer state, requests, usage, waiting;  // out-of-core only; one-word placeholders in-core
    bool paged = false;
    bool lazyReach = false;  // an out-of-core frame's reach can exceed PV_EAGER_LEAVES (PV_LAZY_REACH), set per frame
    int skip = 0;            // the frame's pvk::PV_SKIP_* (the pipeline variant), set by writeFrame
    VulkanBuffer frame, stats, pixels;
    VulkanBuffer colormap;  // the kernel's colormap knots as vec4 (PV_BINDING_COLORMAP)
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    int bandRows = 0;    // VulkanOptions::bandRows
    PixelSubset sub;     // this frame's
    int gridW = 0, gridH = 0;
    std::uint64_t uploaded = 0;  // bytes: VulkanRenderer::bytesUploaded
    bool rebind = true;  // a bound buffer was replaced since the descriptor set was written
    std::function<void(const std::string&)> log;
};

}  // namespace pv
