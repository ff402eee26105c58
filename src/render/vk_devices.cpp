// Describes physical devices and picks one: discrete before integrated before anything else (lavapipe).
#include "render/vk_devices.h"

#include <algorithm>
#include <cctype>

#include "core/error.h"

namespace pv {

namespace {

const char* typeName(VkPhysicalDeviceType t) {
    switch (t) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete";
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated";
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual";
        case VK_PHYSICAL_DEVICE_TYPE_CPU: return "cpu";
        default: return "other";
    }
}

// Lower is preferred; a CPU device such as lavapipe is the fallback that always exists in CI.
int typeRank(VkPhysicalDeviceType t) {
    switch (t) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
        case VK_PHYSICAL_DEVICE_TYPE_CPU: return 3;
        default: return 4;
    }
}

std::string lower(std::string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

std::string listing(const std::vector<VulkanDeviceInfo>& devices) {
    std::string s;
    for (const auto& d : devices) s += (s.empty() ? "" : "; ") + d.describe();
    return s;
}

}  // namespace

std::string VulkanDeviceInfo::describe() const {
    std::string s = std::to_string(index) + ": " + name + " [" + typeName(type);
    if (!driverName.empty()) s += ", " + driverName;
    if (!driverInfo.empty()) s += ", " + driverInfo;
    s += "]";
    if (!unusable.empty()) s += " (unusable: " + unusable + ")";
    return s;
}

int computeQueueFamily(VkPhysicalDevice d) {
    std::uint32_t n = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(d, &n, nullptr);
    std::vector<VkQueueFamilyProperties> families(n);
    vkGetPhysicalDeviceQueueFamilyProperties(d, &n, families.data());
    for (std::uint32_t i = 0; i < n; ++i)
        if ((families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) && families[i].queueCount > 0) return int(i);
    return -1;
}

int presentQueueFamily(VkPhysicalDevice d, VkSurfaceKHR surface) {
    std::uint32_t ne = 0;
    vkEnumerateDeviceExtensionProperties(d, nullptr, &ne, nullptr);
    std::vector<VkExtensionProperties> exts(ne);
    vkEnumerateDeviceExtensionProperties(d, nullptr, &ne, exts.data());
    bool swapchain = false;
    for (const auto& e : exts) swapchain = swapchain || std::string(e.extensionName) == VK_KHR_SWAPCHAIN_EXTENSION_NAME;
    if (!swapchain) return -1;
    std::uint32_t n = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(d, &n, nullptr);
    std::vector<VkQueueFamilyProperties> families(n);
    vkGetPhysicalDeviceQueueFamilyProperties(d, &n, families.data());
    const VkQueueFlags need = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
    for (std::uint32_t i = 0; i < n; ++i) {
        VkBool32 present = VK_FALSE;
        if ((families[i].queueFlags & need) == need && families[i].queueCount > 0 &&
            vkGetPhysicalDeviceSurfaceSupportKHR(d, i, surface, &present) == VK_SUCCESS && present)
            return int(i);
    }
    return -1;
}

VulkanDeviceInfo describeDevice(VkPhysicalDevice d, int index) {
    VulkanDeviceInfo info;
    info.index = index;
    VkPhysicalDeviceProperties props;
    vkGetPhysicalDeviceProperties(d, &props);
    info.name = props.deviceName;
    info.type = props.deviceType;
    info.apiVersion = props.apiVersion;
    if (props.apiVersion < VK_API_VERSION_1_2) {
        // The 1.2 property and feature structs may not be chained for older devices.
        info.unusable = "Vulkan " + std::to_string(VK_API_VERSION_MAJOR(props.apiVersion)) + "." +
                        std::to_string(VK_API_VERSION_MINOR(props.apiVersion)) + " only; pvcast needs 1.2";
        return info;
    }
    VkPhysicalDeviceDriverProperties driver{};
    driver.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES;
    VkPhysicalDeviceProperties2 props2{};
    props2.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2;
    props2.pNext = &driver;
    vkGetPhysicalDeviceProperties2(d, &props2);
    info.driverName = driver.driverName;
    info.driverInfo = driver.driverInfo;

    VkPhysicalDeviceVulkan12Features f12{};
    f12.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES;
    VkPhysicalDeviceFeatures2 f2{};
    f2.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2;
    f2.pNext = &f12;
    vkGetPhysicalDeviceFeatures2(d, &f2);
    if (!f12.bufferDeviceAddress) info.unusable = "no bufferDeviceAddress";
    else if (!f12.scalarBlockLayout) info.unusable = "no scalarBlockLayout";
    else if (computeQueueFamily(d) < 0) info.unusable = "no compute queue";
    return info;
}

int chooseDevice(const std::vector<VulkanDeviceInfo>& devices, const std::string& spec) {
    if (devices.empty()) throw Error("no Vulkan device found (install a driver, e.g. mesa-vulkan-drivers for lavapipe)");
    int chosen = -1;
    if (spec.empty()) {
        for (const auto& d : devices)
            if (d.unusable.empty() && (chosen < 0 || typeRank(d.type) < typeRank(devices[std::size_t(chosen)].type)))
                chosen = d.index;
        if (chosen < 0) throw Error("no Vulkan device can run pvcast: " + listing(devices));
        return chosen;
    }
    bool digits = spec.size() <= 6 && std::all_of(spec.begin(), spec.end(), [](char c) { return c >= '0' && c <= '9'; });
    if (digits) {
        chosen = std::stoi(spec);
        if (chosen >= int(devices.size()))
            throw Error("--device " + spec + ": no such Vulkan device; there are: " + listing(devices));
    } else {
        std::string want = lower(spec);
        // A usable match wins over an earlier unusable one (two drivers may expose the same GPU).
        for (const auto& d : devices)
            if (lower(d.name).find(want) != std::string::npos &&
                (chosen < 0 || (d.unusable.empty() && !devices[std::size_t(chosen)].unusable.empty())))
                chosen = d.index;
        if (chosen < 0) throw Error("--device '" + spec + "' matches no Vulkan device; there are: " + listing(devices));
    }
    const VulkanDeviceInfo& d = devices[std::size_t(chosen)];
    if (!d.unusable.empty()) throw Error("Vulkan device " + d.describe() + " cannot run pvcast");
    return chosen;
}

}  // namespace pv
