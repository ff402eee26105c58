// The window's swapchain, its images' views and framebuffers, and the render pass ImGui draws in.
#pragma once
#include <vulkan/vulkan.h>

#include <vector>

#include "render/vk_context.h"

namespace pv {

// Images are copy destinations (the frame's pixels are copied in before ImGui draws over them, since ImGui 1.86's
// Vulkan backend cannot sample a texture of ours) and copy sources where the surface allows (window captures).
class Swapchain {
public:
    // Builds for the surface's current extent, or `width` x `height` where the surface leaves it to us.
    Swapchain(const VulkanContext& ctx, int width, int height);
    ~Swapchain();
    Swapchain(const Swapchain&) = delete;
    Swapchain& operator=(const Swapchain&) = delete;

    VkSwapchainKHR handle() const { return swapchain_; }
    VkFormat format() const { return format_; }
    bool bgra() const { return format_ == VK_FORMAT_B8G8R8A8_UNORM; }  // else R8G8B8A8_UNORM
    VkExtent2D extent() const { return extent_; }
    VkRenderPass renderPass() const { return renderPass_; }
    std::uint32_t imageCount() const { return std::uint32_t(images_.size()); }
    std::uint32_t minImageCount() const { return minImages_; }
    VkImage image(std::uint32_t i) const { return images_[i]; }
    VkFramebuffer framebuffer(std::uint32_t i) const { return framebuffers_[i]; }
    bool canCapture() const { return canCapture_; }
    VkPresentModeKHR presentMode() const { return mode_; }

private:
    const VulkanContext& ctx_;
    VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
    VkFormat format_ = VK_FORMAT_UNDEFINED;
    VkExtent2D extent_{};
    VkPresentModeKHR mode_ = VK_PRESENT_MODE_FIFO_KHR;
    std::uint32_t minImages_ = 2;
    bool canCapture_ = false;
    VkRenderPass renderPass_ = VK_NULL_HANDLE;
    std::vector<VkImage> images_;
    std::vector<VkImageView> views_;
    std::vector<VkFramebuffer> framebuffers_;
};

}  // namespace pv
