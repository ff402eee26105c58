// The Vulkan renderer's state, shared by vulkan_renderer.cpp (frames) and vk_upload.cpp (data upload).
#pragma once
#include "render/vk_buffer.h"
#include "render/vk_context.h"
#include "render/vk_pipeline.h"
#include "render/vulkan_renderer.h"

namespace pv {

struct VulkanRenderer::Impl {
    explicit Impl(const VulkanOptions& o);
    ~Impl();

    VulkanContext ctx;
    VulkanPipeline pipeline;
    VulkanBuffer mask, pages, pool;  // set by upload()
    VulkanBuffer frame, stats, pixels;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    int bandRows = 0;    // VulkanOptions::bandRows
    bool rebind = true;  // a bound buffer was replaced since the descriptor set was written
    std::function<void(const std::string&)> log;
};

}  // namespace pv
