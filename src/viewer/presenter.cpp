// Per frame: wait for its slot, acquire an image, copy the pixels in, let ImGui draw over them, present.
#include "viewer/presenter.h"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_vulkan.h>

#include <algorithm>
#include <cstring>

#include "core/error.h"
#include "render/vk_check.h"

namespace pv {

namespace {

constexpr std::size_t kFramesInFlight = 2;

void checkImGui(VkResult r) { vkCheck(r, "ImGui's Vulkan backend"); }

void imageBarrier(VkCommandBuffer cmd, VkImage image, VkImageLayout from, VkImageLayout to, VkPipelineStageFlags srcStage,
                  VkAccessFlags src, VkPipelineStageFlags dstStage, VkAccessFlags dst) {
    VkImageMemoryBarrier b{};
    b.sType = VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER;
    b.srcAccessMask = src;
    b.dstAccessMask = dst;
    b.oldLayout = from;
    b.newLayout = to;
    b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.image = image;
    b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    vkCmdPipelineBarrier(cmd, srcStage, dstStage, 0, 0, nullptr, 0, nullptr, 1, &b);
}

VkSemaphore semaphore(VkDevice dev) {
    VkSemaphoreCreateInfo si{};
    si.sType = VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO;
    VkSemaphore s = VK_NULL_HANDLE;
    PV_VK_CHECK(vkCreateSemaphore(dev, &si, nullptr, &s));
    return s;
}

// RGBA <-> the swapchain's byte order (BGRA swaps red and blue; the swap is its own inverse).
void copyPixels(const std::uint8_t* from, std::uint8_t* to, std::size_t pixels, bool swapRedBlue) {
    if (!swapRedBlue) {
        std::memcpy(to, from, pixels * 4);
        return;
    }
    for (std::size_t i = 0; i < pixels; ++i) {
        to[4 * i + 0] = from[4 * i + 2];
        to[4 * i + 1] = from[4 * i + 1];
        to[4 * i + 2] = from[4 * i + 0];
        to[4 * i + 3] = 255;
    }
}

}  // namespace

Presenter::Presenter(GLFWwindow* window, const VulkanContext& ctx) : window_(window), ctx_(ctx) {
    VkDevice dev = ctx.device();
    frames_.resize(kFramesInFlight);
    for (InFlight& f : frames_) {
        VkCommandBufferAllocateInfo ai{};
        ai.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
        ai.commandPool = ctx.commandPool();
        ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        ai.commandBufferCount = 1;
        PV_VK_CHECK(vkAllocateCommandBuffers(dev, &ai, &f.cmd));
        VkFenceCreateInfo fi{};
        fi.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
        fi.flags = VK_FENCE_CREATE_SIGNALED_BIT;
        PV_VK_CHECK(vkCreateFence(dev, &fi, nullptr, &f.fence));
        f.acquired = semaphore(dev);
    }
    rebuild();
}

Presenter::~Presenter() {
    VkDevice dev = ctx_.device();
    vkDeviceWaitIdle(dev);
    shutdownImGui();
    for (InFlight& f : frames_) {
        vkDestroySemaphore(dev, f.acquired, nullptr);
        vkDestroyFence(dev, f.fence, nullptr);
        vkFreeCommandBuffers(dev, ctx_.commandPool(), 1, &f.cmd);
    }
    for (VkSemaphore s : rendered_) vkDestroySemaphore(dev, s, nullptr);
}

void Presenter::rebuild() {
    VkDevice dev = ctx_.device();
    PV_VK_CHECK(vkDeviceWaitIdle(dev));
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    swapchain_.reset();
    swapchain_ = std::make_unique<Swapchain>(ctx_, std::max(w, 1), std::max(h, 1));
    for (VkSemaphore s : rendered_) vkDestroySemaphore(dev, s, nullptr);
    rendered_.clear();
    for (std::uint32_t i = 0; i < swapchain_->imageCount(); ++i) rendered_.push_back(semaphore(dev));
    if (imgui_) ImGui_ImplVulkan_SetMinImageCount(swapchain_->minImageCount());
}

void Presenter::initImGui() {
    // ImGui 1.86 allocates its font's descriptor set from a pool of ours.
    VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 4};
    VkDescriptorPoolCreateInfo pi{};
    pi.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
    pi.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
    pi.maxSets = 4;
    pi.poolSizeCount = 1;
    pi.pPoolSizes = &size;
    PV_VK_CHECK(vkCreateDescriptorPool(ctx_.device(), &pi, nullptr, &imguiPool_));
    ImGui_ImplVulkan_InitInfo info{};
    info.Instance = ctx_.instance();
    info.PhysicalDevice = ctx_.physicalDevice();
    info.Device = ctx_.device();
    info.QueueFamily = ctx_.queueFamily();
    info.Queue = ctx_.queue();
    info.DescriptorPool = imguiPool_;
    info.Subpass = 0;
    info.MinImageCount = swapchain_->minImageCount();
    info.ImageCount = swapchain_->imageCount();
    info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    info.CheckVkResultFn = checkImGui;
    // 1.86's API: the render pass is an argument, and the font is uploaded through a command buffer of ours.
    if (!ImGui_ImplVulkan_Init(&info, swapchain_->renderPass())) throw Error("ImGui's Vulkan backend failed to start");
    imgui_ = true;
    ctx_.submitAndWait([](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); });
    ImGui_ImplVulkan_DestroyFontUploadObjects();
}

void Presenter::shutdownImGui() {
    // ImGui frees its buffers and pipeline: no frame in flight may still use them.
    vkDeviceWaitIdle(ctx_.device());
    if (imgui_) ImGui_ImplVulkan_Shutdown();
    imgui_ = false;
    if (imguiPool_) vkDestroyDescriptorPool(ctx_.device(), imguiPool_, nullptr);
    imguiPool_ = VK_NULL_HANDLE;
}

bool Presenter::present(const std::uint8_t* rgba, int w, int h, ImDrawData* ui, bool capture) {
    VkDevice dev = ctx_.device();
    InFlight& f = frames_[next_];
    PV_VK_CHECK(vkWaitForFences(dev, 1, &f.fence, VK_TRUE, UINT64_MAX));
    std::uint32_t image = 0;
    VkResult r = vkAcquireNextImageKHR(dev, swapchain_->handle(), UINT64_MAX, f.acquired, VK_NULL_HANDLE, &image);
    if (r == VK_ERROR_OUT_OF_DATE_KHR) {
        rebuild();
        return false;
    }
    if (r != VK_SUBOPTIMAL_KHR) vkCheck(r, "vkAcquireNextImageKHR");
    PV_VK_CHECK(vkResetFences(dev, 1, &f.fence));
    const VkDeviceSize bytes = VkDeviceSize(w) * VkDeviceSize(h) * 4;
    if (!f.staging || f.staging.size() < bytes)
        f.staging = VulkanBuffer(ctx_, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, VulkanBuffer::Memory::HostVisible, "the frame's pixels");
    copyPixels(rgba, static_cast<std::uint8_t*>(f.staging.mapping()), std::size_t(w) * std::size_t(h), swapchain_->bgra());
    const VkExtent2D ext = swapchain_->extent();
    capture = capture && swapchain_->canCapture();
    if (capture && (!readback_ || readback_.size() < VkDeviceSize(ext.width) * ext.height * 4))
        readback_ = VulkanBuffer(ctx_, VkDeviceSize(ext.width) * ext.height * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                 VulkanBuffer::Memory::HostVisible, "the window capture");
    record(f, image, w, h, ui, capture);

    const VkPipelineStageFlags wait = VK_PIPELINE_STAGE_TRANSFER_BIT;
    VkSubmitInfo si{};
    si.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
    si.waitSemaphoreCount = 1;
    si.pWaitSemaphores = &f.acquired;
    si.pWaitDstStageMask = &wait;
    si.commandBufferCount = 1;
    si.pCommandBuffers = &f.cmd;
    si.signalSemaphoreCount = 1;
    si.pSignalSemaphores = &rendered_[image];
    PV_VK_CHECK(vkQueueSubmit(ctx_.queue(), 1, &si, f.fence));
    VkSwapchainKHR sc = swapchain_->handle();
    VkPresentInfoKHR pi{};
    pi.sType = VK_STRUCTURE_TYPE_PRESENT_INFO_KHR;
    pi.waitSemaphoreCount = 1;
    pi.pWaitSemaphores = &rendered_[image];
    pi.swapchainCount = 1;
    pi.pSwapchains = &sc;
    pi.pImageIndices = &image;
    const VkResult pr = vkQueuePresentKHR(ctx_.queue(), &pi);
    next_ = (next_ + 1) % frames_.size();
    if (capture) {
        PV_VK_CHECK(vkWaitForFences(dev, 1, &f.fence, VK_TRUE, UINT64_MAX));
        captured_.resize(std::size_t(ext.width) * ext.height * 4);
        copyPixels(static_cast<const std::uint8_t*>(readback_.mapping()), captured_.data(), std::size_t(ext.width) * ext.height,
                   swapchain_->bgra());
        if (!swapchain_->bgra())
            for (std::size_t i = 3; i < captured_.size(); i += 4) captured_[i] = 255;
        capturedExtent_ = ext;
    }
    if (pr == VK_ERROR_OUT_OF_DATE_KHR || pr == VK_SUBOPTIMAL_KHR || r == VK_SUBOPTIMAL_KHR) rebuild();
    else vkCheck(pr, "vkQueuePresentKHR");
    return true;
}

void Presenter::record(InFlight& f, std::uint32_t image, int w, int h, ImDrawData* ui, bool capture) {
    VkCommandBuffer cmd = f.cmd;
    const VkImage img = swapchain_->image(image);
    const VkExtent2D ext = swapchain_->extent();
    PV_VK_CHECK(vkResetCommandBuffer(cmd, 0));
    VkCommandBufferBeginInfo bi{};
    bi.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
    bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    PV_VK_CHECK(vkBeginCommandBuffer(cmd, &bi));
    imageBarrier(cmd, img, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_TRANSFER_BIT, 0,
                 VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
    if (std::uint32_t(w) < ext.width || std::uint32_t(h) < ext.height) {
        const VkClearColorValue black{{0, 0, 0, 1}};
        const VkImageSubresourceRange all{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        vkCmdClearColorImage(cmd, img, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &black, 1, &all);
        imageBarrier(cmd, img, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                     VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                     VK_ACCESS_TRANSFER_WRITE_BIT);
    }
    VkBufferImageCopy region{};
    region.bufferRowLength = std::uint32_t(w);
    region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    region.imageExtent = {std::min(std::uint32_t(w), ext.width), std::min(std::uint32_t(h), ext.height), 1};
    vkCmdCopyBufferToImage(cmd, f.staging.handle(), img, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);

    VkRenderPassBeginInfo rp{};
    rp.sType = VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO;
    rp.renderPass = swapchain_->renderPass();
    rp.framebuffer = swapchain_->framebuffer(image);
    rp.renderArea.extent = ext;
    vkCmdBeginRenderPass(cmd, &rp, VK_SUBPASS_CONTENTS_INLINE);
    if (ui) ImGui_ImplVulkan_RenderDrawData(ui, cmd);
    vkCmdEndRenderPass(cmd);

    if (capture) {
        imageBarrier(cmd, img, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                     VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
                     VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
        VkBufferImageCopy back{};
        back.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        back.imageExtent = {ext.width, ext.height, 1};
        vkCmdCopyImageToBuffer(cmd, img, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback_.handle(), 1, &back);
        imageBarrier(cmd, img, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                     VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, 0);
        VkBufferMemoryBarrier hb{};
        hb.sType = VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER;
        hb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
        hb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
        hb.srcQueueFamilyIndex = hb.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
        hb.buffer = readback_.handle();
        hb.size = VK_WHOLE_SIZE;
        vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 0, nullptr, 1, &hb, 0, nullptr);
    }
    PV_VK_CHECK(vkEndCommandBuffer(cmd));
}

}  // namespace pv
