// The CPU and Vulkan sides of a FrameRenderer's container frames: what each keeps resident and how it renders.
#include "render/frame_backend.h"

#include <cstdio>

#include "container/pvb_file.h"
#include "container/sparse_source.h"
#include "core/clock.h"
#include "render/cpu_renderer.h"
#include "render/memory_budget.h"
#include "render/paged_cpu_renderer.h"
#include "render/vulkan_renderer.h"

namespace pv {

namespace {

std::string seconds(double s) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f s", s);
    return buf;
}

class CpuBackend final : public FrameBackend {
public:
    explicit CpuBackend(const RendererOptions& o) : opt_(o) {}
    const char* name() const override { return "cpu"; }
    std::string deviceName() const override { return "CPU (TBB)"; }
    std::string driverName() const override { return "none"; }
    std::uint64_t bytesUploaded() const override { return 0; }
    std::vector<std::string> validationMessages() const override { return {}; }
    bool needsContainer() const override { return false; }
    std::uint64_t defaultBudget() const override { return defaultHostBudget(); }

    bool loadAll(const PvbFile& c) override {
        if (sparse_) return false;
        const auto t = Clock::now();
        sparse_ = std::make_unique<SparseSource>(c, opt_.progress);
        log("container: " + std::to_string(c.leafCount()) + " bricks decoded in " + seconds(since(t)));
        return true;
    }
    Image render(const pvk::pv_grid& g, const pvk::pv_render_params& p, RenderStats* work, const PixelSubset& sub) override {
        return renderCpu(*sparse_, g, p, work, opt_.progress, sub);
    }
    void preparePaged(const PvbFile& c, std::size_t slots) override {
        if (!pool_) pool_ = std::make_unique<CpuBrickPool>(c, slots);
    }
    Image renderPaged(const pvk::pv_grid& g, const pvk::pv_render_params& p, BrickPager& pager, RenderStats* work,
                      const PixelSubset& sub) override {
        return pool_->render(g, p, pager, work, opt_.progress, opt_.log, sub);
    }
    void drop() override {
        sparse_.reset();
        pool_.reset();
    }

private:
    void log(const std::string& line) const {
        if (opt_.log) opt_.log(line);
    }
    RendererOptions opt_;
    std::unique_ptr<SparseSource> sparse_;
    std::unique_ptr<CpuBrickPool> pool_;
};

class VulkanBackend final : public FrameBackend {
public:
    explicit VulkanBackend(const RendererOptions& o) : log_(o.log) {
        VulkanOptions vo = o.vulkan;
        vo.device = o.device;
        vo.log = o.log;
        vk_ = std::make_unique<VulkanRenderer>(vo);
        log("vulkan device: " + vk_->deviceName() + " (driver " + vk_->driverName() + ")");
    }
    const char* name() const override { return "vulkan"; }
    std::string deviceName() const override { return vk_->deviceName(); }
    std::string driverName() const override { return vk_->driverName(); }
    std::uint64_t bytesUploaded() const override { return vk_->bytesUploaded(); }
    std::vector<std::string> validationMessages() const override { return vk_->validationMessages(); }
    bool needsContainer() const override { return true; }
    std::uint64_t defaultBudget() const override { return defaultDeviceBudget(vk_->deviceHeapBytes()); }

    bool loadAll(const PvbFile& c) override {
        if (uploaded_) return false;
        const auto t = Clock::now();
        uploadContainer(*vk_, c);
        uploaded_ = true;
        log("upload: " + std::to_string(c.leafCount()) + " bricks in " + seconds(since(t)));
        return true;
    }
    Image render(const pvk::pv_grid& g, const pvk::pv_render_params& p, RenderStats* work, const PixelSubset& sub) override {
        return vk_->render(g, p, work, sub);
    }
    void preparePaged(const PvbFile& c, std::size_t slots) override {
        if (uploaded_) return;
        vk_->uploadPaged(c.maskBytes(), slots);
        uploaded_ = true;
    }
    Image renderPaged(const pvk::pv_grid& g, const pvk::pv_render_params& p, BrickPager& pager, RenderStats* work,
                      const PixelSubset& sub) override {
        return vk_->renderPaged(g, p, pager, work, sub);
    }
    void drop() override { uploaded_ = false; }

private:
    void log(const std::string& line) const {
        if (log_) log_(line);
    }
    std::function<void(const std::string&)> log_;
    std::unique_ptr<VulkanRenderer> vk_;
    bool uploaded_ = false;  // the in-core pool, or the paged pool's topology, since the last drop()
};

}  // namespace

std::unique_ptr<FrameBackend> makeCpuBackend(const RendererOptions& o) { return std::make_unique<CpuBackend>(o); }
std::unique_ptr<FrameBackend> makeVulkanBackend(const RendererOptions& o) { return std::make_unique<VulkanBackend>(o); }

}  // namespace pv
