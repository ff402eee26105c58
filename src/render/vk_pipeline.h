// The render.comp compute pipeline: its descriptor set layout (shaders/shared/bindings.h), pipeline and one set.
#pragma once
#include <vulkan/vulkan.h>

#include "render/vk_context.h"

namespace pv {

// The buffers behind the bindings of shaders/shared/bindings.h.
struct PipelineBuffers {
    VkBuffer mask, pages, frame, pixels, stats, state, requests, usage;
};

class VulkanPipeline {
public:
    explicit VulkanPipeline(const VulkanContext& ctx);
    ~VulkanPipeline();
    VulkanPipeline(const VulkanPipeline&) = delete;
    VulkanPipeline& operator=(const VulkanPipeline&) = delete;

    // Points the set's storage-buffer bindings (PV_BINDING_*) at whole buffers. The set must be idle.
    void bind(const PipelineBuffers& b);
    // Binds the in-core or the out-of-core pipeline (render.comp specialised on PV_PAGED) and the set.
    void record(VkCommandBuffer cmd, bool paged) const;

private:
    void destroy();

    const VulkanContext& ctx_;
    VkShaderModule module_ = VK_NULL_HANDLE;
    VkDescriptorSetLayout setLayout_ = VK_NULL_HANDLE;
    VkPipelineLayout layout_ = VK_NULL_HANDLE;
    VkPipeline pipelines_[2] = {VK_NULL_HANDLE, VK_NULL_HANDLE};  // PV_PAGED = 0, 1
    VkDescriptorPool descriptorPool_ = VK_NULL_HANDLE;
    VkDescriptorSet set_ = VK_NULL_HANDLE;
};

}  // namespace pv
