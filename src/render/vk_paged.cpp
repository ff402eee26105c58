// The Vulkan side of the out-of-core pass loop: dispatches over a band or its waiting rays, bricks staged into the pool.
#include <algorithm>

#include "container/brick_codec.h"
#include "container/pvb_file.h"
#include "core/clock.h"
#include "core/error.h"
#include "render/brick_pager.h"
#include "render/paged_frame.h"
#include "render/vk_renderer_impl.h"

namespace pv {

namespace {

// Bricks decoded per upload batch: bounds the host staging copy to about 96 MiB however large the pool.
constexpr std::size_t kBatchBricks = 4096;

class VulkanPasses final : public PagedPasses {
public:
    VulkanPasses(VulkanRenderer::Impl& m, const pvk::pv_grid& g, const pvk::pv_render_params& p, std::uint32_t bandRays,
                 const BrickPager& pager)
        : m_(m), grid_(g), p_(p), bandRays_(bandRays), leaves_(pager.pageTable().size()), slots_(pager.slots()) {}

    PassResult runPass(int y0, int rows, std::uint32_t pass, bool resume, Image&) override {
        // Two lists of band indices: each resumed pass reads the one its predecessor wrote; pass one runs the
        // whole band and lists what waits from entry 0.
        if (!resume) lists_ = VulkanWaitLists{};
        m_.writeFrame(grid_, p_, y0, int(pass), lists_);
        std::uint64_t c[PV_STAT_COUNT] = {};
        if (resume) m_.dispatchWaiting(lists_.count, c);
        else m_.dispatchBand(y0, rows, m_.gridW, c);
        PassResult r;
        r.ran = resume ? lists_.count : std::uint64_t(rows) * std::uint64_t(m_.gridW);
        r.waiting = c[PV_STAT_WAITING];
        r.work.samples = c[PV_STAT_SAMPLES];
        r.work.seeds = c[PV_STAT_SEEDS];
        r.work.hits = c[PV_STAT_HITS];
        lists_.count = std::uint32_t(r.waiting);
        lists_.in = lists_.out;
        lists_.out = lists_.in == 0 ? bandRays_ : 0;
        return r;
    }

    void readRequests(std::vector<std::uint32_t>& keys, std::vector<std::uint32_t>& usage) override {
        keys.resize(leaves_);
        usage.resize(slots_);
        m_.requests.read(keys.data(), keys.size() * 4);
        m_.usage.read(usage.data(), usage.size() * 4);
    }

    void load(const std::vector<BrickPager::Load>& loads, BrickPager& pager) override {
        PagingStats& ps = pager.stats();
        const VkDeviceSize brickBytes = VkDeviceSize(kBrickFloats) * sizeof(float);
        for (std::size_t b0 = 0; b0 < loads.size(); b0 += kBatchBricks) {
            const std::size_t nb = std::min(kBatchBricks, loads.size() - b0);
            std::vector<BrickPager::Load> batch(loads.begin() + std::ptrdiff_t(b0), loads.begin() + std::ptrdiff_t(b0 + nb));
            staging_.resize(nb * kBrickFloats);
            pager.fetch(batch, [&](std::size_t i) { return staging_.data() + i * kBrickFloats; });
            auto tu = Clock::now();
            std::vector<VkBufferCopy> regions(nb);
            for (std::size_t i = 0; i < nb; ++i) regions[i] = VkBufferCopy{i * brickBytes, batch[i].slot * brickBytes, brickBytes};
            m_.pool.writeRegions(staging_.data(), regions);
            ps.bytesUploaded += nb * brickBytes;
            m_.uploaded += nb * brickBytes;
            ps.uploadSeconds += since(tu);
        }
        auto tp = Clock::now();
        const std::size_t leaves = pager.pageTable().size();
        m_.pages.write(pager.pageTable().data(), leaves * sizeof(std::int32_t));
        ps.bytesUploaded += leaves * sizeof(std::int32_t);
        m_.uploaded += leaves * sizeof(std::int32_t);
        ps.uploadSeconds += since(tp);
    }

    void endBand(int y0, int rows, Image& img) override { m_.readBand(p_, y0, rows, img); }

private:
    VulkanRenderer::Impl& m_;
    const pvk::pv_grid& grid_;
    const pvk::pv_render_params& p_;
    std::uint32_t bandRays_;
    std::size_t leaves_, slots_;
    VulkanWaitLists lists_;
    std::vector<float> staging_;
};

}  // namespace

std::uint64_t VulkanRenderer::deviceHeapBytes() const { return largestDeviceHeap(impl_->ctx.memory()); }

Image VulkanRenderer::renderPaged(const pvk::pv_grid& grid, const pvk::pv_render_params& params, BrickPager& pager,
                                  RenderStats* stats, const PixelSubset& subset) {
    Impl& m = *impl_;
    m.setSubset(params, subset);
    if (!m.paged) throw Error("internal: VulkanRenderer::renderPaged needs uploadPaged first");
    if (m.usage.size() != VkDeviceSize(pager.slots()) * 4) throw Error("internal: the pager's slot count differs from the pool's");
    if (m.pages.size() < pager.pageTable().size() * 4) throw Error("internal: the pager belongs to another container");

    const int rows = m.rowsPerBand(params);
    const VkDeviceSize stateBytes = VkDeviceSize(rows) * VkDeviceSize(m.gridW) * sizeof(pvk::pv_ray_state);
    checkDescriptorRange(m.ctx, stateBytes, "the ray states of a band");
    if (m.state.size() < stateBytes) {
        m.state = VulkanBuffer(m.ctx, stateBytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, VulkanBuffer::Memory::DeviceLocal,
                               "the ray states");
        m.rebind = true;
    }
    const std::uint32_t bandRays = std::uint32_t(rows) * std::uint32_t(m.gridW);
    const VkDeviceSize listBytes = 2 * VkDeviceSize(bandRays) * sizeof(std::uint32_t);
    checkDescriptorRange(m.ctx, listBytes, "the waiting-ray lists of a band");
    if (m.waiting.size() < listBytes) {
        m.waiting = VulkanBuffer(m.ctx, listBytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, VulkanBuffer::Memory::DeviceLocal,
                                 "the waiting rays");
        m.rebind = true;
    }
    // The host's bound on a sample's reach, the one minPoolSlots sizes the pool by, picks the pipeline variant.
    m.lazyReach = bricksPerSample(params.newton.max_wander, pager.file().info().lattice) > PV_EAGER_LEAVES;
    m.prepareFrame(params);
    VulkanPasses passes(m, grid, params, bandRays, pager);
    return renderPagedFrame(passes, pager, m.gridW, m.gridH, rows, stats, nullptr, m.log);
}

}  // namespace pv
