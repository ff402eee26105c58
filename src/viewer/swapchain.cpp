// Swapchain set-up: an 8-bit UNORM format (the frame's bytes are shown as they are), mailbox presentation where the
// surface offers it (no tearing, and the renderer never blocks on a display refresh), FIFO otherwise.
#include "viewer/swapchain.h"

#include <algorithm>

#include "core/error.h"
#include "render/vk_check.h"

namespace pv {

namespace {

VkSurfaceFormatKHR chooseFormat(VkPhysicalDevice d, VkSurfaceKHR s) {
    std::uint32_t n = 0;
    PV_VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(d, s, &n, nullptr));
    std::vector<VkSurfaceFormatKHR> formats(n);
    PV_VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(d, s, &n, formats.data()));
    for (VkFormat want : {VK_FORMAT_B8G8R8A8_UNORM, VK_FORMAT_R8G8B8A8_UNORM})
        for (const auto& f : formats)
            if (f.format == want) return f;
    throw Error("the window's surface offers no 8-bit UNORM format (B8G8R8A8 or R8G8B8A8) to show frames in");
}

VkPresentModeKHR chooseMode(VkPhysicalDevice d, VkSurfaceKHR s) {
    std::uint32_t n = 0;
    PV_VK_CHECK(vkGetPhysicalDeviceSurfacePresentModesKHR(d, s, &n, nullptr));
    std::vector<VkPresentModeKHR> modes(n);
    PV_VK_CHECK(vkGetPhysicalDeviceSurfacePresentModesKHR(d, s, &n, modes.data()));
    return std::find(modes.begin(), modes.end(), VK_PRESENT_MODE_MAILBOX_KHR) != modes.end() ? VK_PRESENT_MODE_MAILBOX_KHR
                                                                                             : VK_PRESENT_MODE_FIFO_KHR;
}

}  // namespace

Swapchain::Swapchain(const VulkanContext& ctx, int width, int height) : ctx_(ctx) {
    VkSurfaceCapabilitiesKHR caps;
    PV_VK_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(ctx.physicalDevice(), ctx.surface(), &caps));
    if (!(caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_DST_BIT))
        throw Error("the window's surface cannot take copies (no TRANSFER_DST usage), which the viewer shows frames by");
    canCapture_ = (caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT) != 0;
    const VkSurfaceFormatKHR format = chooseFormat(ctx.physicalDevice(), ctx.surface());
    format_ = format.format;
    mode_ = chooseMode(ctx.physicalDevice(), ctx.surface());
    if (caps.currentExtent.width != 0xFFFFFFFFu) extent_ = caps.currentExtent;
    else
        extent_ = {std::clamp(std::uint32_t(width), caps.minImageExtent.width, caps.maxImageExtent.width),
                   std::clamp(std::uint32_t(height), caps.minImageExtent.height, caps.maxImageExtent.height)};
    minImages_ = caps.minImageCount + 1;
    if (caps.maxImageCount > 0) minImages_ = std::min(minImages_, caps.maxImageCount);

    VkSwapchainCreateInfoKHR ci{};
    ci.sType = VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR;
    ci.surface = ctx.surface();
    ci.minImageCount = minImages_;
    ci.imageFormat = format.format;
    ci.imageColorSpace = format.colorSpace;
    ci.imageExtent = extent_;
    ci.imageArrayLayers = 1;
    ci.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
                    (canCapture_ ? VK_IMAGE_USAGE_TRANSFER_SRC_BIT : 0);
    ci.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
    ci.preTransform = caps.currentTransform;
    ci.compositeAlpha = (caps.supportedCompositeAlpha & VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR)
                            ? VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR
                            : VkCompositeAlphaFlagBitsKHR(caps.supportedCompositeAlpha & -caps.supportedCompositeAlpha);
    ci.presentMode = mode_;
    ci.clipped = VK_TRUE;
    VkDevice dev = ctx.device();
    PV_VK_CHECK(vkCreateSwapchainKHR(dev, &ci, nullptr, &swapchain_));
    std::uint32_t n = 0;
    PV_VK_CHECK(vkGetSwapchainImagesKHR(dev, swapchain_, &n, nullptr));
    images_.resize(n);
    PV_VK_CHECK(vkGetSwapchainImagesKHR(dev, swapchain_, &n, images_.data()));

    // The frame was copied in first, so the pass loads the image instead of clearing it, and hands it to present.
    VkAttachmentDescription color{};
    color.format = format_;
    color.samples = VK_SAMPLE_COUNT_1_BIT;
    color.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;
    color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    color.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    color.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    color.initialLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
    color.finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
    VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkSubpassDescription sub{};
    sub.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    sub.colorAttachmentCount = 1;
    sub.pColorAttachments = &ref;
    VkSubpassDependency dep{};
    dep.srcSubpass = VK_SUBPASS_EXTERNAL;
    dep.dstSubpass = 0;
    dep.srcStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
    dep.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    dep.dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    dep.dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    VkRenderPassCreateInfo rp{};
    rp.sType = VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO;
    rp.attachmentCount = 1;
    rp.pAttachments = &color;
    rp.subpassCount = 1;
    rp.pSubpasses = &sub;
    rp.dependencyCount = 1;
    rp.pDependencies = &dep;
    PV_VK_CHECK(vkCreateRenderPass(dev, &rp, nullptr, &renderPass_));

    for (VkImage img : images_) {
        VkImageViewCreateInfo vi{};
        vi.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO;
        vi.image = img;
        vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
        vi.format = format_;
        vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        VkImageView view = VK_NULL_HANDLE;
        PV_VK_CHECK(vkCreateImageView(dev, &vi, nullptr, &view));
        views_.push_back(view);
        VkFramebufferCreateInfo fi{};
        fi.sType = VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO;
        fi.renderPass = renderPass_;
        fi.attachmentCount = 1;
        fi.pAttachments = &view;
        fi.width = extent_.width;
        fi.height = extent_.height;
        fi.layers = 1;
        VkFramebuffer fb = VK_NULL_HANDLE;
        PV_VK_CHECK(vkCreateFramebuffer(dev, &fi, nullptr, &fb));
        framebuffers_.push_back(fb);
    }
}

Swapchain::~Swapchain() {
    VkDevice dev = ctx_.device();
    for (VkFramebuffer fb : framebuffers_) vkDestroyFramebuffer(dev, fb, nullptr);
    for (VkImageView v : views_) vkDestroyImageView(dev, v, nullptr);
    if (renderPass_) vkDestroyRenderPass(dev, renderPass_, nullptr);
    if (swapchain_) vkDestroySwapchainKHR(dev, swapchain_, nullptr);
}

}  // namespace pv
