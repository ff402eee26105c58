// Shows frames in the window: each frame's pixels copied into a swapchain image, Dear ImGui drawn over them.
#pragma once
#include <memory>
#include <vector>

#include "render/vk_buffer.h"
#include "render/vk_context.h"
#include "viewer/swapchain.h"

struct GLFWwindow;
struct ImDrawData;

namespace pv {

class Presenter {
public:
    // `ctx` is a presenting context made with the window's surface (render/vk_context.h).
    Presenter(GLFWwindow* window, const VulkanContext& ctx);
    ~Presenter();
    Presenter(const Presenter&) = delete;
    Presenter& operator=(const Presenter&) = delete;

    // Sets up ImGui's Vulkan backend on this device and uploads its font (after ImGui::CreateContext).
    void initImGui();
    void shutdownImGui();

    // Shows `rgba` (w x h, row 0 on top) with `ui` drawn over it. A frame smaller than the swapchain (the window
    // just grew) sits at the top-left on black. When `capture`, also reads the shown image back (captured()).
    // Returns false when the window changed under the swapchain: it was rebuilt and nothing was shown.
    bool present(const std::uint8_t* rgba, int w, int h, ImDrawData* ui, bool capture = false);

    // The image the last capturing present() showed, RGBA, row 0 on top: the window as the user saw it.
    const std::vector<std::uint8_t>& captured() const { return captured_; }
    VkExtent2D capturedExtent() const { return capturedExtent_; }
    VkExtent2D extent() const { return swapchain_->extent(); }
    const Swapchain& swapchain() const { return *swapchain_; }

private:
    // One frame in flight: its command buffer, fence, acquire semaphore and the staging copy of its pixels.
    struct InFlight {
        VkCommandBuffer cmd = VK_NULL_HANDLE;
        VkFence fence = VK_NULL_HANDLE;
        VkSemaphore acquired = VK_NULL_HANDLE;
        VulkanBuffer staging;
    };
    void rebuild();
    void record(InFlight& f, std::uint32_t image, int w, int h, ImDrawData* ui, bool capture);

    GLFWwindow* window_;
    const VulkanContext& ctx_;
    std::unique_ptr<Swapchain> swapchain_;
    std::vector<VkSemaphore> rendered_;  // per swapchain image: what its present waits for
    std::vector<InFlight> frames_;
    std::size_t next_ = 0;
    VkDescriptorPool imguiPool_ = VK_NULL_HANDLE;
    bool imgui_ = false;
    VulkanBuffer readback_;
    std::vector<std::uint8_t> captured_;
    VkExtent2D capturedExtent_{};
};

}  // namespace pv
