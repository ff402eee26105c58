// Creates the headless instance, the validation messenger, the chosen device and its compute queue.
#include "render/vk_context.h"

#include <cstring>
#include <mutex>

#include "core/error.h"
#include "render/vk_check.h"
#include "render/vk_devices.h"

namespace pv {

struct VulkanContext::Messages {
    std::mutex mutex;
    std::vector<std::string> list;
    std::function<void(const std::string&)> log;
};

namespace {

const char* const kValidationLayer = "VK_LAYER_KHRONOS_validation";

VKAPI_ATTR VkBool32 VKAPI_CALL onDebugMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                              VkDebugUtilsMessageTypeFlagsEXT, const VkDebugUtilsMessengerCallbackDataEXT* data,
                                              void* user) {
    auto* m = static_cast<VulkanContext::Messages*>(user);
    std::string line = (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) ? "error: " : "warning: ";
    if (data->pMessageIdName) line += std::string(data->pMessageIdName) + ": ";
    line += data->pMessage ? data->pMessage : "";
    std::lock_guard<std::mutex> lock(m->mutex);
    m->list.push_back(line);
    if (m->log) m->log("vulkan " + line);
    return VK_FALSE;  // never abort the call: the tests want to see every message, not a failed call
}

VkDebugUtilsMessengerCreateInfoEXT messengerInfo(VulkanContext::Messages* m) {
    VkDebugUtilsMessengerCreateInfoEXT ci{};
    ci.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT;
    ci.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    ci.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                     VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    ci.pfnUserCallback = onDebugMessage;
    ci.pUserData = m;
    return ci;
}

bool hasLayer(const char* name) {
    std::uint32_t n = 0;
    PV_VK_CHECK(vkEnumerateInstanceLayerProperties(&n, nullptr));
    std::vector<VkLayerProperties> layers(n);
    PV_VK_CHECK(vkEnumerateInstanceLayerProperties(&n, layers.data()));
    for (const auto& l : layers)
        if (std::strcmp(l.layerName, name) == 0) return true;
    return false;
}

bool hasExtension(const char* layer, const char* name) {
    std::uint32_t n = 0;
    PV_VK_CHECK(vkEnumerateInstanceExtensionProperties(layer, &n, nullptr));
    std::vector<VkExtensionProperties> exts(n);
    PV_VK_CHECK(vkEnumerateInstanceExtensionProperties(layer, &n, exts.data()));
    for (const auto& e : exts)
        if (std::strcmp(e.extensionName, name) == 0) return true;
    return false;
}

// No surface or window extensions unless a presenting front end asks: pvcast renders into buffers, so it runs on
// servers and in CI.
VkInstance createInstance(bool validation, VulkanContext::Messages* m, const std::vector<std::string>& extra = {}) {
    std::uint32_t version = VK_API_VERSION_1_0;
    // A 1.0 loader lacks vkEnumerateInstanceVersion, so look it up instead of linking to it.
    auto enumerateVersion =
        reinterpret_cast<PFN_vkEnumerateInstanceVersion>(vkGetInstanceProcAddr(nullptr, "vkEnumerateInstanceVersion"));
    if (enumerateVersion) PV_VK_CHECK(enumerateVersion(&version));
    if (version < VK_API_VERSION_1_2) throw Error("the Vulkan loader is older than 1.2, which pvcast needs");

    VkApplicationInfo app{};
    app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
    app.pApplicationName = "pvcast";
    app.pEngineName = "pvcast";
    app.apiVersion = VK_API_VERSION_1_2;
    std::vector<const char*> layers, exts;
    for (const std::string& e : extra) {
        if (!hasExtension(nullptr, e.c_str())) throw Error("the Vulkan loader lacks the instance extension " + e);
        exts.push_back(e.c_str());
    }
    VkDebugUtilsMessengerCreateInfoEXT debug = messengerInfo(m);
    VkInstanceCreateInfo ci{};
    ci.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
    ci.pApplicationInfo = &app;
    if (validation) {
        if (!hasLayer(kValidationLayer))
            throw Error("--validation needs VK_LAYER_KHRONOS_validation (Debian: vulkan-validationlayers)");
        if (!hasExtension(nullptr, VK_EXT_DEBUG_UTILS_EXTENSION_NAME) &&
            !hasExtension(kValidationLayer, VK_EXT_DEBUG_UTILS_EXTENSION_NAME))
            throw Error("--validation needs the VK_EXT_debug_utils instance extension");
        layers.push_back(kValidationLayer);
        exts.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
        // Chained here, the messenger also sees what instance creation and destruction report.
        ci.pNext = &debug;
    }
    ci.enabledLayerCount = std::uint32_t(layers.size());
    ci.ppEnabledLayerNames = layers.data();
    ci.enabledExtensionCount = std::uint32_t(exts.size());
    ci.ppEnabledExtensionNames = exts.data();
    VkInstance instance = VK_NULL_HANDLE;
    VkResult r = vkCreateInstance(&ci, nullptr, &instance);
    if (r == VK_ERROR_INCOMPATIBLE_DRIVER) throw Error("no Vulkan driver is installed (vkCreateInstance: VK_ERROR_INCOMPATIBLE_DRIVER)");
    vkCheck(r, "vkCreateInstance");
    return instance;
}

std::vector<VkPhysicalDevice> physicalDevices(VkInstance instance) {
    std::uint32_t n = 0;
    PV_VK_CHECK(vkEnumeratePhysicalDevices(instance, &n, nullptr));
    std::vector<VkPhysicalDevice> devices(n);
    PV_VK_CHECK(vkEnumeratePhysicalDevices(instance, &n, devices.data()));
    devices.resize(n);
    return devices;
}

std::vector<VulkanDeviceInfo> describeAll(const std::vector<VkPhysicalDevice>& devices) {
    std::vector<VulkanDeviceInfo> infos;
    for (std::size_t i = 0; i < devices.size(); ++i) infos.push_back(describeDevice(devices[i], int(i)));
    return infos;
}

}  // namespace

VulkanContext::VulkanContext(const Options& o) : messages_(std::make_unique<Messages>()), forceStaging_(o.forceStaging) {
    messages_->log = o.log;
    try {
        instance_ = createInstance(o.validation, messages_.get(), o.instanceExtensions);
        if (o.validation) {
            auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
                vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
            if (!create) throw Error("--validation: vkCreateDebugUtilsMessengerEXT is missing");
            VkDebugUtilsMessengerCreateInfoEXT ci = messengerInfo(messages_.get());
            PV_VK_CHECK(create(instance_, &ci, nullptr, &messenger_));
        }
        std::vector<VkPhysicalDevice> devices = physicalDevices(instance_);
        std::vector<VulkanDeviceInfo> infos = describeAll(devices);
        std::vector<int> presentFamily(devices.size(), -1);
        if (o.surface) {
            surface_ = o.surface(instance_);
            for (std::size_t i = 0; i < devices.size(); ++i) {
                presentFamily[i] = presentQueueFamily(devices[i], surface_);
                if (presentFamily[i] < 0 && infos[i].unusable.empty()) infos[i].unusable = "cannot present to this window";
            }
            bool any = false;
            for (const auto& d : infos) any = any || d.unusable.empty();
            if (!any) throw Error("no Vulkan device can present to this window");
        }
        int index = chooseDevice(infos, o.device);
        physical_ = devices[std::size_t(index)];
        info_ = infos[std::size_t(index)];
        if (o.log) o.log("Vulkan device " + info_.describe());

        VkPhysicalDeviceMaintenance3Properties m3{};
        m3.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES;
        VkPhysicalDeviceProperties2 props2{};
        props2.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2;
        props2.pNext = &m3;
        vkGetPhysicalDeviceProperties2(physical_, &props2);
        properties_ = props2.properties;
        maxAllocation_ = m3.maxMemoryAllocationSize;
        vkGetPhysicalDeviceMemoryProperties(physical_, &memory_);

        family_ = std::uint32_t(o.surface ? presentFamily[std::size_t(index)] : computeQueueFamily(physical_));
        float priority = 1.0f;
        VkDeviceQueueCreateInfo qi{};
        qi.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
        qi.queueFamilyIndex = family_;
        qi.queueCount = 1;
        qi.pQueuePriorities = &priority;
        // render.comp reaches the brick pool through a device address and reads the frame block in scalar layout.
        VkPhysicalDeviceVulkan12Features f12{};
        f12.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES;
        f12.bufferDeviceAddress = VK_TRUE;
        f12.scalarBlockLayout = VK_TRUE;
        VkPhysicalDeviceFeatures2 f2{};
        f2.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2;
        f2.pNext = &f12;
        VkDeviceCreateInfo dci{};
        dci.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
        dci.pNext = &f2;
        dci.queueCreateInfoCount = 1;
        dci.pQueueCreateInfos = &qi;
        const char* swapchain = VK_KHR_SWAPCHAIN_EXTENSION_NAME;
        if (o.surface) {
            dci.enabledExtensionCount = 1;
            dci.ppEnabledExtensionNames = &swapchain;
        }
        PV_VK_CHECK(vkCreateDevice(physical_, &dci, nullptr, &device_));
        vkGetDeviceQueue(device_, family_, 0, &queue_);

        VkCommandPoolCreateInfo pci{};
        pci.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
        pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
        pci.queueFamilyIndex = family_;
        PV_VK_CHECK(vkCreateCommandPool(device_, &pci, nullptr, &pool_));
    } catch (...) {
        destroy();
        throw;
    }
}

VulkanContext::~VulkanContext() { destroy(); }

void VulkanContext::destroy() {
    if (pool_) vkDestroyCommandPool(device_, pool_, nullptr);
    if (device_) vkDestroyDevice(device_, nullptr);
    if (surface_) vkDestroySurfaceKHR(instance_, surface_, nullptr);
    if (messenger_) {
        auto destroyMessenger = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
        if (destroyMessenger) destroyMessenger(instance_, messenger_, nullptr);
    }
    if (instance_) vkDestroyInstance(instance_, nullptr);
    pool_ = VK_NULL_HANDLE;
    device_ = VK_NULL_HANDLE;
    surface_ = VK_NULL_HANDLE;
    messenger_ = VK_NULL_HANDLE;
    instance_ = VK_NULL_HANDLE;
}

void VulkanContext::submitAndWait(const std::function<void(VkCommandBuffer)>& record) const {
    VkCommandBufferAllocateInfo ai{};
    ai.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
    ai.commandPool = pool_;
    ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    ai.commandBufferCount = 1;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    PV_VK_CHECK(vkAllocateCommandBuffers(device_, &ai, &cmd));
    VkFence fence = VK_NULL_HANDLE;
    try {
        VkCommandBufferBeginInfo bi{};
        bi.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
        bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        PV_VK_CHECK(vkBeginCommandBuffer(cmd, &bi));
        record(cmd);
        PV_VK_CHECK(vkEndCommandBuffer(cmd));
        VkFenceCreateInfo fi{};
        fi.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
        PV_VK_CHECK(vkCreateFence(device_, &fi, nullptr, &fence));
        VkSubmitInfo si{};
        si.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
        si.commandBufferCount = 1;
        si.pCommandBuffers = &cmd;
        PV_VK_CHECK(vkQueueSubmit(queue_, 1, &si, fence));
        PV_VK_CHECK(vkWaitForFences(device_, 1, &fence, VK_TRUE, UINT64_MAX));
    } catch (...) {
        // After a failed submit or a lost device nothing may still be pending; waiting makes freeing safe.
        vkDeviceWaitIdle(device_);
        if (fence) vkDestroyFence(device_, fence, nullptr);
        vkFreeCommandBuffers(device_, pool_, 1, &cmd);
        throw;
    }
    vkDestroyFence(device_, fence, nullptr);
    vkFreeCommandBuffers(device_, pool_, 1, &cmd);
}

std::vector<std::string> VulkanContext::messages() const {
    std::lock_guard<std::mutex> lock(messages_->mutex);
    return messages_->list;
}

std::vector<VulkanDeviceInfo> VulkanContext::listDevices() {
    VkInstance instance = createInstance(false, nullptr);
    std::vector<VulkanDeviceInfo> infos;
    try {
        infos = describeAll(physicalDevices(instance));
    } catch (...) {
        vkDestroyInstance(instance, nullptr);
        throw;
    }
    vkDestroyInstance(instance, nullptr);
    return infos;
}

bool VulkanContext::vulkanAvailable(std::string* why) {
    try {
        VulkanContext ctx{Options{}};
        return true;
    } catch (const std::exception& e) {
        if (why) *why = e.what();
        return false;
    }
}

}  // namespace pv
