// Physical-device queries behind --device: descriptions, requirement checks and the default ranking.
#pragma once
#include <vulkan/vulkan.h>

#include <string>
#include <vector>

#include "render/vk_context.h"

namespace pv {

// The first queue family with compute, or -1.
int computeQueueFamily(VkPhysicalDevice d);
// The first queue family with graphics and compute that can present to `surface` (and the device has
// VK_KHR_swapchain), or -1.
int presentQueueFamily(VkPhysicalDevice d, VkSurfaceKHR surface);

// Name, driver strings and whether the device has what render.comp needs (Vulkan 1.2, buffer device address,
// scalar block layout, a compute queue).
VulkanDeviceInfo describeDevice(VkPhysicalDevice d, int index);

// The index that `spec` selects ("" = best usable by type, digits = index, else a case-insensitive name part);
// throws pv::Error listing the devices when nothing usable matches.
int chooseDevice(const std::vector<VulkanDeviceInfo>& devices, const std::string& spec);

}  // namespace pv
