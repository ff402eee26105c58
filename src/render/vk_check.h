// Turns failed Vulkan calls into pv::Error naming the call and its VkResult (VK_ERROR_OUT_OF_DEVICE_MEMORY...).
#pragma once
#include <vulkan/vulkan.h>

#include <string>

namespace pv {

// The enumerator's name, e.g. "VK_ERROR_DEVICE_LOST"; unknown codes come back as "VkResult(-1000999)".
std::string vkResultName(VkResult r);

// Throws pv::Error("Vulkan: <what> failed: <name>") unless r is VK_SUCCESS.
void vkCheck(VkResult r, const std::string& what);

}  // namespace pv

// Wraps one Vulkan call; the error names the call's source text so a failure points at the line.
#define PV_VK_CHECK(call) ::pv::vkCheck((call), #call)
