// The render.comp compute pipeline: its descriptor set layout (shaders/shared/bindings.h), pipeline and one set.
#pragma once
#include <vulkan/vulkan.h>

#include "render/vk_context.h"

namespace pv {

// The buffers behind the bindings of shaders/shared/bindings.h.
struct PipelineBuffers {
    VkBufferView mask, poolTexels;
    VkBuffer pages, frame, pixels, stats, state, requests, usage, waiting, colormap;
};

class VulkanPipeline {
public:
    explicit VulkanPipeline(const VulkanContext& ctx);
    ~VulkanPipeline();
    VulkanPipeline(const VulkanPipeline&) = delete;
    VulkanPipeline& operator=(const VulkanPipeline&) = delete;

    // Points the set's storage-buffer bindings (PV_BINDING_*) at whole buffers. The set must be idle.
    void bind(const PipelineBuffers& b);
    // Binds render.comp specialised on PV_PAGED (in-core or out-of-core), PV_SKIP_MODE (pvk::PV_SKIP_*) and
    // PV_POOL_TEXELS (bricks read through the pool's texel view or its device address), and the set. Each variant
    // is compiled on its first use.
    void record(VkCommandBuffer cmd, bool paged, int skip, bool poolTexels, bool lazyReach);
    // Creates the variant now, so that frame timings leave it out; true when it is new (the caller then also
    // runs it once: lavapipe compiles to machine code only at the first dispatch).
    bool prepare(bool paged, int skip, bool poolTexels, bool lazyReach);

private:
    void destroy();
    VkPipeline& slot(bool paged, int skip, bool poolTexels, bool lazyReach);
    VkPipeline variant(bool paged, int skip, bool poolTexels, bool lazyReach);

    const VulkanContext& ctx_;
    VkShaderModule module_ = VK_NULL_HANDLE;
    VkDescriptorSetLayout setLayout_ = VK_NULL_HANDLE;
    VkPipelineLayout layout_ = VK_NULL_HANDLE;
    VkPipeline pipelines_[2][3][2][2] = {};  // [PV_PAGED][PV_SKIP_MODE][PV_POOL_TEXELS][PV_LAZY_REACH]
    VkDescriptorPool descriptorPool_ = VK_NULL_HANDLE;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace pv
