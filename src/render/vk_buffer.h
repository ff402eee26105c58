// RAII Vulkan buffers with their own memory: device-local (mapped when the device allows, else staged) or host.
#pragma once
#include <vulkan/vulkan.h>

#include <cstdint>
#include <string>
#include <vector>

#include "render/vk_context.h"

namespace pv {

class VulkanBuffer {
public:
    // DeviceLocal: what shaders read and write; lives in host-visible device memory where that is the device's
    // main heap (lavapipe, integrated GPUs, resizable BAR), else behind staging copies. HostVisible: staging.
    enum class Memory { DeviceLocal, HostVisible };

    VulkanBuffer() = default;
    // `what` names the buffer in errors ("the brick pool"). Transfer usage is always added for staging.
    VulkanBuffer(const VulkanContext& ctx, VkDeviceSize size, VkBufferUsageFlags usage, Memory memory, std::string what);
    ~VulkanBuffer();
    VulkanBuffer(VulkanBuffer&& o) noexcept;
    VulkanBuffer& operator=(VulkanBuffer&& o) noexcept;
    VulkanBuffer(const VulkanBuffer&) = delete;
    VulkanBuffer& operator=(const VulkanBuffer&) = delete;

    explicit operator bool() const { return buffer_ != VK_NULL_HANDLE; }
    VkBuffer handle() const { return buffer_; }
    VkDeviceSize size() const { return size_; }
    void* mapping() const { return map_; }  // null unless the memory is host-visible
    // Needs VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT at creation.
    VkDeviceAddress address() const;

    // Copies host data in (directly when mapped, else through a staging buffer and a waited submit). The
    // device must not be using the buffer; later commands on the queue see the data.
    void write(const void* src, VkDeviceSize bytes, VkDeviceSize offset = 0);
    // Scattered write: region r copies r.size bytes from src + r.srcOffset to r.dstOffset, all in one staged
    // submit per 64 MiB rather than one per region (brick loads into pool slots).
    void writeRegions(const void* src, const std::vector<VkBufferCopy>& regions);
    // Copies device data out; earlier commands' writes must have been made visible to transfer and host reads.
    void read(void* dst, VkDeviceSize bytes, VkDeviceSize offset = 0) const;

private:
    void release();
    void checkRange(VkDeviceSize bytes, VkDeviceSize offset) const;

    const VulkanContext* ctx_ = nullptr;
    VkBuffer buffer_ = VK_NULL_HANDLE;
    VkDeviceMemory memory_ = VK_NULL_HANDLE;
    VkDeviceSize size_ = 0;
    void* map_ = nullptr;
    bool cached_ = false;  // host reads of the mapping are fast (not write-combined)
    std::string what_;
};

// A texel view of a whole buffer (render.comp's uniform texel bindings), destroyed with this object; it must
// not outlive the buffer.
class VulkanTexelView {
public:
    VulkanTexelView() = default;
    VulkanTexelView(const VulkanContext& ctx, const VulkanBuffer& buffer, VkFormat format);
    ~VulkanTexelView() { release(); }
    VulkanTexelView(VulkanTexelView&& o) noexcept { *this = std::move(o); }
    VulkanTexelView& operator=(VulkanTexelView&& o) noexcept;
    VulkanTexelView(const VulkanTexelView&) = delete;
    VulkanTexelView& operator=(const VulkanTexelView&) = delete;

    VkBufferView handle() const { return view_; }

private:
    void release();

    const VulkanContext* ctx_ = nullptr;
    VkBufferView view_ = VK_NULL_HANDLE;
};

// The size of the largest device-local memory heap.
VkDeviceSize largestDeviceHeap(const VkPhysicalDeviceMemoryProperties& mp);

// "1.5 GiB", "12.0 MiB", "512 B": sizes in error messages.
std::string formatBytes(std::uint64_t bytes);

// A descriptor may span at most maxStorageBufferRange (128 MiB on lavapipe); throws pv::Error naming `what`.
void checkDescriptorRange(const VulkanContext& ctx, VkDeviceSize bytes, const std::string& what);

}  // namespace pv
