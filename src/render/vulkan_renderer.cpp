// Frames on the Vulkan backend: row-band dispatches of render.comp, counters per band, pixels read back once.
#include "render/vulkan_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/clock.h"
#include "render/brick_pager.h"
#include "core/cancel.h"
#include "core/error.h"
#include "render/memory_budget.h"
#include "render/render_options.h"
#include "render/vk_check.h"
#include "render/vk_renderer_impl.h"
#include "shaders/shared/bindings.h"

namespace pv {

namespace {

// kBandPixels (render/memory_budget.h), about 0.25 Mpixel per submit: a 512x512 frame is one band, yet a
// 16k x 16k frame never holds the queue for one very long dispatch (desktop GPUs reset after about 2 s).

}  // namespace

void VulkanRenderer::Impl::setSubset(const pvk::pv_render_params& p, const PixelSubset& s) {
    checkSubset(s);
    sub = s;
    gridW = s.width(p.width);
    gridH = s.height(p.height);
}

// Each band's 32-bit counters are read and cleared after it, so its rays must not count 2^31 samples.
int VulkanRenderer::Impl::rowsPerBand(const pvk::pv_render_params& p) const {
    const int forced = bandRows;
    if (forced > 0) return (forced + PV_WORKGROUP_Y - 1) / PV_WORKGROUP_Y * PV_WORKGROUP_Y;
    pvk::vec3 ext = p.box_hi - p.box_lo;
    double diag = std::sqrt(double(ext.x) * ext.x + double(ext.y) * ext.y + double(ext.z) * ext.z);
    double samplesPerRay = (p.step > 0 ? diag / double(p.step) : 1e9) + 2;
    double byCounter = double(std::int64_t(1) << 31) / (double(gridW) * samplesPerRay);
    double byTime = double(kBandPixels) / double(gridW);
    int rows = int(std::min({byCounter, byTime, double(gridH)}));
    rows = rows / PV_WORKGROUP_Y * PV_WORKGROUP_Y;
    return std::max(rows, PV_WORKGROUP_Y);
}

namespace {

void barrier(VkCommandBuffer cmd, VkPipelineStageFlags srcStage, VkAccessFlags src, VkPipelineStageFlags dstStage,
             VkAccessFlags dst) {
    VkMemoryBarrier mb{};
    mb.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
    mb.srcAccessMask = src;
    mb.dstAccessMask = dst;
    vkCmdPipelineBarrier(cmd, srcStage, dstStage, 0, 1, &mb, 0, nullptr, 0, nullptr);
}

VulkanContext::Options contextOptions(const VulkanOptions& o) {
    VulkanContext::Options c;
    c.device = o.device;
    c.validation = o.validation;
    c.log = o.log;
    c.forceStaging = o.forceStaging;
    return c;
}

}  // namespace

VulkanRenderer::Impl::Impl(const VulkanOptions& o) : ctx(contextOptions(o)), pipeline(ctx), forcePoolAddress(o.forcePoolAddress), bandRows(o.bandRows), log(o.log) {
    frame = VulkanBuffer(ctx, sizeof(pvk::pv_frame), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, VulkanBuffer::Memory::DeviceLocal,
                         "the frame block");
    stats = VulkanBuffer(ctx, PV_STAT_COUNT * sizeof(std::uint32_t), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                         VulkanBuffer::Memory::DeviceLocal, "the ray counters");
    // In-core frames never touch these, but every binding needs a valid buffer.
    state = VulkanBuffer(ctx, 64, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, VulkanBuffer::Memory::DeviceLocal, "the ray states");
    requests = VulkanBuffer(ctx, 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, VulkanBuffer::Memory::DeviceLocal, "the brick requests");
    usage = VulkanBuffer(ctx, 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, VulkanBuffer::Memory::DeviceLocal, "the usage marks");
    waiting = VulkanBuffer(ctx, 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, VulkanBuffer::Memory::DeviceLocal, "the waiting rays");
    poolStub = VulkanBuffer(ctx, 16, VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, VulkanBuffer::Memory::DeviceLocal, "the pool stub");
    // The shader's colormaps come from the C++ kernel's table (std430 pads a vec3 array to vec4).
    std::vector<float> knots;
    for (const pvk::vec3& k : pvk::pv_cmap_knots) knots.insert(knots.end(), {k.x, k.y, k.z, 0.0f});
    colormap = VulkanBuffer(ctx, knots.size() * sizeof(float), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, VulkanBuffer::Memory::DeviceLocal,
                            "the colormaps");
    colormap.write(knots.data(), knots.size() * sizeof(float));
    VkCommandBufferAllocateInfo ai{};
    ai.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
    ai.commandPool = ctx.commandPool();
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    PV_VK_CHECK(vkAllocateCommandBuffers(ctx.device(), &ai, &cmd));
    VkFenceCreateInfo fi{};
    fi.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
    vkCheck(vkCreateFence(ctx.device(), &fi, nullptr, &fence), "vkCreateFence");
}

VulkanRenderer::Impl::~Impl() {
    // Every submit is waited for, but an exception may have left one in flight.
    vkDeviceWaitIdle(ctx.device());
    if (fence) vkDestroyFence(ctx.device(), fence, nullptr);
    if (cmd) vkFreeCommandBuffers(ctx.device(), ctx.commandPool(), 1, &cmd);
}

VulkanRenderer::VulkanRenderer(const VulkanOptions& o) : impl_(std::make_unique<Impl>(o)) {}
VulkanRenderer::~VulkanRenderer() = default;

std::string VulkanRenderer::deviceName() const { return impl_->ctx.info().name; }

std::string VulkanRenderer::driverName() const {
    const VulkanDeviceInfo& i = impl_->ctx.info();
    return i.driverInfo.empty() ? i.driverName : i.driverName + ", " + i.driverInfo;
}

std::uint64_t VulkanRenderer::bytesUploaded() const { return impl_->uploaded; }

std::vector<std::string> VulkanRenderer::validationMessages() const { return impl_->ctx.messages(); }

void VulkanRenderer::Impl::prepareFrame(const pvk::pv_render_params& params) {
    if (!pool) throw Error("internal: VulkanRenderer::render called before upload");
    if (params.width < 1 || params.height < 1) throw Error("internal: render size must be positive");
    const auto t0 = Clock::now();
    const bool fresh = pipeline.prepare(paged, params.skip, poolTexels, lazyReach);
    // Pixel records are per band and read back after each, so the image size is not bounded by one descriptor.
    const VkDeviceSize bandBytes = VkDeviceSize(rowsPerBand(params)) * VkDeviceSize(gridW) * sizeof(pvk::pv_out_pixel);
    checkDescriptorRange(ctx, bandBytes, "the pixel records of a " + std::to_string(gridW) + " pixels wide band");
    if (!pixels || pixels.size() < bandBytes) {
        pixels = VulkanBuffer(ctx, bandBytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, VulkanBuffer::Memory::DeviceLocal,
                              "the pixel records");
        rebind = true;
    }
    if (rebind) {
        pipeline.bind(PipelineBuffers{maskView.handle(), poolView.handle(), pages.handle(), frame.handle(), pixels.handle(), stats.handle(),
                                      state.handle(), requests.handle(), usage.handle(), waiting.handle(), colormap.handle()});
        rebind = false;
    }
    if (fresh) {
        // lavapipe compiles a pipeline to machine code at its first dispatch (seconds, unless Mesa's shader cache
        // holds it), so a dispatch whose rays all return at once (width 0) takes that out of the frame's time.
        pvk::pv_frame idle{};
        idle.subset.stride = 1;
        frame.write(&idle, sizeof idle);
        skip = params.skip;
        std::uint64_t unused[PV_STAT_COUNT] = {};
        dispatchBand(0, PV_WORKGROUP_Y, PV_WORKGROUP_X, unused);
        if (log) {
            char line[128];
            std::snprintf(line, sizeof line, "compiled the %s pipeline for --skip %s in %.2f s",
                          !paged ? "in-core" : lazyReach ? "out-of-core (lazy reach)" : "out-of-core", skipName(params.skip),
                          since(t0));
            log(line);
        }
    }
}

void VulkanRenderer::Impl::writeFrame(const pvk::pv_grid& grid, const pvk::pv_render_params& params, int y0, int passNo,
                                      VulkanWaitLists lists) {
    pvk::pv_frame f{};
    f.grid = grid;
    f.params = params;
    VkDeviceAddress a = pool.address();
    f.pool_lo = std::uint32_t(a & 0xffffffffu);
    f.pool_hi = std::uint32_t(a >> 32);
    f.pass = passNo;
    f.band_y0 = y0;
    f.wait_count = lists.count;
    f.wait_in = lists.in;
    f.wait_out = lists.out;
    f.subset = sub.kernel();
    frame.write(&f, sizeof f);
    skip = params.skip;
}

void VulkanRenderer::Impl::dispatchBand(int y0, int rows, int width, std::uint64_t counters[PV_STAT_COUNT]) {
    dispatch(std::uint32_t(y0 / PV_WORKGROUP_Y), std::uint32_t((width + PV_WORKGROUP_X - 1) / PV_WORKGROUP_X),
             std::uint32_t((rows + PV_WORKGROUP_Y - 1) / PV_WORKGROUP_Y), counters);
}

void VulkanRenderer::Impl::dispatchWaiting(std::uint32_t rays, std::uint64_t counters[PV_STAT_COUNT]) {
    const std::uint32_t perGroup = PV_WORKGROUP_X * PV_WORKGROUP_Y, groups = (rays + perGroup - 1) / perGroup;
    if (groups > ctx.limits().maxComputeWorkGroupCount[0])
        throw Error(std::to_string(rays) + " waiting rays need " + std::to_string(groups) + " workgroups; this device " +
                    "dispatches at most " + std::to_string(ctx.limits().maxComputeWorkGroupCount[0]) + " (use narrower bands)");
    dispatch(0, groups, 1, counters);
}

void VulkanRenderer::Impl::dispatch(std::uint32_t baseY, std::uint32_t groupsX, std::uint32_t groupsY,
                                    std::uint64_t counters[PV_STAT_COUNT]) {
    PV_VK_CHECK(vkResetCommandBuffer(cmd, 0));
    VkCommandBufferBeginInfo bi{};
    bi.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    PV_VK_CHECK(vkBeginCommandBuffer(cmd, &bi));
    vkCmdFillBuffer(cmd, stats.handle(), 0, VK_WHOLE_SIZE, 0);
    // The host has read the previous pass's requests; each pass records its own.
    if (paged) vkCmdFillBuffer(cmd, requests.handle(), 0, VK_WHOLE_SIZE, kNoRequest);
    barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
            VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
    pipeline.record(cmd, paged, skip, poolTexels, lazyReach);
    vkCmdDispatchBase(cmd, 0, baseY, 0, groupsX, groupsY, 1);
    // Counters, requests, usage marks and pixels go to the host either directly (mapped memory) or through a
    // staging copy; the next band's fills are transfer writes after these shader writes.
    barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
            VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_HOST_BIT,
            VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_HOST_READ_BIT);
    PV_VK_CHECK(vkEndCommandBuffer(cmd));
    VkSubmitInfo si{};
    si.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
    si.commandBufferCount = 1;
    si.pCommandBuffers = &cmd;
    PV_VK_CHECK(vkQueueSubmit(ctx.queue(), 1, &si, fence));
    PV_VK_CHECK(vkWaitForFences(ctx.device(), 1, &fence, VK_TRUE, UINT64_MAX));
    PV_VK_CHECK(vkResetFences(ctx.device(), 1, &fence));
    std::uint32_t c[PV_STAT_COUNT];
    stats.read(c, sizeof c);
    for (int i = 0; i < PV_STAT_COUNT; ++i) counters[i] += c[i];
}

void VulkanRenderer::Impl::readBand(const pvk::pv_render_params& params, int y0, int rows, Image& img) const {
    const std::size_t n = std::size_t(gridW) * std::size_t(rows), first = std::size_t(y0) * std::size_t(gridW);
    std::vector<pvk::pv_out_pixel> out(n);
    pixels.read(out.data(), VkDeviceSize(n) * sizeof(pvk::pv_out_pixel));
    for (std::size_t i = 0; i < n; ++i) img.set(first + i, out[i].rgba, out[i].cls, out[i].depth);
}

Image VulkanRenderer::render(const pvk::pv_grid& grid, const pvk::pv_render_params& params, RenderStats* stats,
                             const PixelSubset& subset) {
    Impl& m = *impl_;
    if (m.paged) throw Error("internal: VulkanRenderer::render needs in-core data (upload), not uploadPaged");
    m.setSubset(params, subset);
    m.prepareFrame(params);
    const int rows = m.rowsPerBand(params);
    std::uint64_t counters[PV_STAT_COUNT] = {};
    Image img(m.gridW, m.gridH);
    auto start = Clock::now();
    for (int y0 = 0; y0 < m.gridH; y0 += rows) {
        checkCancelled();
        const int bandRows = std::min(rows, m.gridH - y0);
        m.writeFrame(grid, params, y0, 0);
        m.dispatchBand(y0, bandRows, m.gridW, counters);
        m.readBand(params, y0, bandRows, img);
    }
    RenderStats total;
    total.samples = counters[PV_STAT_SAMPLES];
    total.seeds = counters[PV_STAT_SEEDS];
    total.hits = counters[PV_STAT_HITS];
    total.seconds = since(start);
    if (stats) *stats = total;
    if (m.log)
        m.log("Vulkan frame " + std::to_string(params.width) + "x" + std::to_string(params.height) + ": " +
              std::to_string((m.gridH + rows - 1) / rows) + " band(s), " + std::to_string(total.seconds) + " s" +
              (subset.whole() ? "" : " (every " + std::to_string(subset.stride) + "th pixel from (" + std::to_string(subset.x) +
                                         ", " + std::to_string(subset.y) + "))"));
    return img;
}

std::vector<std::string> listVulkanDevices() {
    std::vector<std::string> lines;
    for (const auto& d : VulkanContext::listDevices()) lines.push_back(d.describe());
    return lines;
}

bool vulkanAvailable(std::string* why) { return VulkanContext::vulkanAvailable(why); }

bool vulkanGpuAvailable(std::string* why) {
    try {
        VulkanContext ctx{VulkanContext::Options{}};
        if (ctx.info().type != VK_PHYSICAL_DEVICE_TYPE_CPU) return true;
        if (why) *why = "the only Vulkan device is a CPU implementation (" + ctx.info().name + ")";
        return false;
    } catch (const std::exception& e) {
        if (why) *why = e.what();
        return false;
    }
}

}  // namespace pv
