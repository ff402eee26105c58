// A Vulkan 1.2 context: instance, optional validation, device choice, one queue. Headless (compute) for the
// renderer; a front end that presents (the viewer) adds its window system's surface.
#pragma once
#include <vulkan/vulkan.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace pv {

// What the device list shows and what the default choice ranks by.
struct VulkanDeviceInfo {
    int index = 0;
    std::string name, driverName, driverInfo;
    VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
    std::uint32_t apiVersion = 0;
    std::string unusable;  // why pvcast cannot render on it ("" when it can)
    // "0: llvmpipe (LLVM 15.0.6, 256 bits) [cpu, llvmpipe, Mesa 22.3.6 (LLVM 15.0.6)]"
    std::string describe() const;
};

class VulkanContext {
public:
    struct Options {
        std::string device;      // "" = first discrete GPU, else integrated, else any; or an index; or a name part
        bool validation = false; // VK_LAYER_KHRONOS_validation with a messenger that collects what it reports
        std::function<void(const std::string&)> log;  // verbose lines (device choice, validation messages)
        bool forceStaging = false;  // never map device-local memory: runs a discrete GPU's copy path anywhere
        // Presenting: these instance extensions too (the window system's), a surface made from the instance, and
        // then only devices with a graphics queue that can present to it, with VK_KHR_swapchain enabled.
        std::vector<std::string> instanceExtensions;
        std::function<VkSurfaceKHR(VkInstance)> surface;
    };

    explicit VulkanContext(const Options& o);
    ~VulkanContext();
    VulkanContext(const VulkanContext&) = delete;
    VulkanContext& operator=(const VulkanContext&) = delete;

    VkInstance instance() const { return instance_; }
    VkPhysicalDevice physicalDevice() const { return physical_; }
    VkDevice device() const { return device_; }
    VkQueue queue() const { return queue_; }
    std::uint32_t queueFamily() const { return family_; }
    VkCommandPool commandPool() const { return pool_; }
    VkSurfaceKHR surface() const { return surface_; }  // VK_NULL_HANDLE when headless
    const VulkanDeviceInfo& info() const { return info_; }
    const VkPhysicalDeviceLimits& limits() const { return properties_.limits; }
    const VkPhysicalDeviceMemoryProperties& memory() const { return memory_; }
    VkDeviceSize maxAllocationSize() const { return maxAllocation_; }
    bool forceStaging() const { return forceStaging_; }

    // Records into a one-shot command buffer, submits it and waits. The queue is used from one thread at a time.
    void submitAndWait(const std::function<void(VkCommandBuffer)>& record) const;

    // Warnings and errors the validation layer (or loader) reported so far; empty without validation.
    std::vector<std::string> messages() const;

    // Every physical device, usable or not, in the loader's order (the indices --device takes).
    static std::vector<VulkanDeviceInfo> listDevices();

    // Whether a context with default options can be created; `why` gets the reason when not.
    static bool vulkanAvailable(std::string* why = nullptr);

    struct Messages;  // shared with the debug callback, which may run on driver threads

private:
    void destroy();

    std::unique_ptr<Messages> messages_;
    VkInstance instance_ = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
    VkSurfaceKHR surface_ = VK_NULL_HANDLE;
    VkPhysicalDevice physical_ = VK_NULL_HANDLE;
    VkDevice device_ = VK_NULL_HANDLE;
    VkQueue queue_ = VK_NULL_HANDLE;
    std::uint32_t family_ = 0;
    VkCommandPool pool_ = VK_NULL_HANDLE;
    VulkanDeviceInfo info_;
    VkPhysicalDeviceProperties properties_{};
    VkPhysicalDeviceMemoryProperties memory_{};
    VkDeviceSize maxAllocation_ = 0;
    bool forceStaging_ = false;
};

}  // namespace pv
