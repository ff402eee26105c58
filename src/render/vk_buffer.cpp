// Buffer creation, memory type choice, and chunked staging for devices whose memory the host cannot map.
#include "render/vk_buffer.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <utility>

#include "core/error.h"
#include "render/vk_check.h"

namespace pv {

namespace {

// Staging moves data in slices so uploading a multi-GiB pool never needs a second multi-GiB buffer.
constexpr VkDeviceSize kStagingChunk = VkDeviceSize(64) << 20;

int findMemoryType(const VkPhysicalDeviceMemoryProperties& mp, std::uint32_t bits, VkMemoryPropertyFlags want) {
    for (std::uint32_t i = 0; i < mp.memoryTypeCount; ++i)
        if ((bits & (1u << i)) && (mp.memoryTypes[i].propertyFlags & want) == want) return int(i);
    return -1;
}

int chooseMemoryType(const VkPhysicalDeviceMemoryProperties& mp, std::uint32_t bits, VulkanBuffer::Memory memory) {
    const VkMemoryPropertyFlags host = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    if (memory == VulkanBuffer::Memory::HostVisible) {
        int t = findMemoryType(mp, bits, host | VK_MEMORY_PROPERTY_HOST_CACHED_BIT);
        return t >= 0 ? t : findMemoryType(mp, bits, host);
    }
    // Mapped device memory only where it is the main heap: a discrete GPU's 256 MiB BAR window is too small.
    int t = findMemoryType(mp, bits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT | host);
    if (t >= 0 && mp.memoryHeaps[mp.memoryTypes[t].heapIndex].size >= largestDeviceHeap(mp)) return t;
    t = findMemoryType(mp, bits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    return t >= 0 ? t : findMemoryType(mp, bits, 0);
}

}  // namespace

VkDeviceSize largestDeviceHeap(const VkPhysicalDeviceMemoryProperties& mp) {
    VkDeviceSize best = 0;
    for (std::uint32_t i = 0; i < mp.memoryHeapCount; ++i)
        if (mp.memoryHeaps[i].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT) best = std::max(best, mp.memoryHeaps[i].size);
    return best;
}

std::string formatBytes(std::uint64_t bytes) {
    char s[32];
    if (bytes >= (std::uint64_t(1) << 30)) std::snprintf(s, sizeof s, "%.1f GiB", double(bytes) / double(1 << 30));
    else if (bytes >= (std::uint64_t(1) << 20)) std::snprintf(s, sizeof s, "%.1f MiB", double(bytes) / double(1 << 20));
    else if (bytes >= 1024) std::snprintf(s, sizeof s, "%.1f KiB", double(bytes) / 1024.0);
    else std::snprintf(s, sizeof s, "%llu B", static_cast<unsigned long long>(bytes));
    return s;
}

void checkDescriptorRange(const VulkanContext& ctx, VkDeviceSize bytes, const std::string& what) {
    VkDeviceSize limit = ctx.limits().maxStorageBufferRange;
    if (bytes > limit)
        throw Error("cannot bind " + what + " (" + formatBytes(bytes) + ") as one descriptor: this device's " +
                    "maxStorageBufferRange is " + formatBytes(limit));
}

VulkanBuffer::VulkanBuffer(const VulkanContext& ctx, VkDeviceSize size, VkBufferUsageFlags usage, Memory memory,
                           std::string what)
    : ctx_(&ctx), size_(std::max<VkDeviceSize>(size, 4)), what_(std::move(what)) {
    // Zero-sized buffers are invalid; an empty page table or pool still gets a valid (unused) binding.
    VkBufferCreateInfo bi{};
    bi.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
    bi.size = size_;
    bi.usage = usage | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    bi.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    VkDevice dev = ctx.device();
    vkCheck(vkCreateBuffer(dev, &bi, nullptr, &buffer_), "vkCreateBuffer for " + what_ + " (" + formatBytes(size_) + ")");
    try {
        VkMemoryRequirements req;
        vkGetBufferMemoryRequirements(dev, buffer_, &req);
        if (req.size > ctx.maxAllocationSize())
            throw Error(what_ + " (" + formatBytes(req.size) + ") exceeds this device's maxMemoryAllocationSize of " +
                        formatBytes(ctx.maxAllocationSize()));
        const VkPhysicalDeviceMemoryProperties& mp = ctx.memory();
        int type = chooseMemoryType(mp, req.memoryTypeBits, memory);
        if (type < 0) throw Error("no Vulkan memory type can hold " + what_);
        const VkMemoryType& mt = mp.memoryTypes[type];
        if (req.size > mp.memoryHeaps[mt.heapIndex].size)
            throw Error(what_ + " (" + formatBytes(req.size) + ") exceeds the device's memory heap of " +
                        formatBytes(mp.memoryHeaps[mt.heapIndex].size));
        VkMemoryAllocateFlagsInfo flags{};
        flags.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_FLAGS_INFO;
        flags.flags = VK_MEMORY_ALLOCATE_DEVICE_ADDRESS_BIT;
        VkMemoryAllocateInfo ai{};
        ai.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
        ai.pNext = (usage & VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT) ? &flags : nullptr;
        ai.allocationSize = req.size;
        ai.memoryTypeIndex = std::uint32_t(type);
        vkCheck(vkAllocateMemory(dev, &ai, nullptr, &memory_), "vkAllocateMemory for " + what_ + " (" + formatBytes(req.size) + ")");
        PV_VK_CHECK(vkBindBufferMemory(dev, buffer_, memory_, 0));
        bool mappable = (mt.propertyFlags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) &&
                        (mt.propertyFlags & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
        if (mappable && !(memory == Memory::DeviceLocal && ctx.forceStaging())) {
            vkCheck(vkMapMemory(dev, memory_, 0, VK_WHOLE_SIZE, 0, &map_), "vkMapMemory for " + what_);
            cached_ = (mt.propertyFlags & VK_MEMORY_PROPERTY_HOST_CACHED_BIT) != 0;
        }
    } catch (...) {
        release();
        throw;
    }
}

VulkanTexelView::VulkanTexelView(const VulkanContext& ctx, const VulkanBuffer& buffer, VkFormat format) : ctx_(&ctx) {
    VkBufferViewCreateInfo vi{};
    vi.sType = VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO;
    vi.buffer = buffer.handle();
    vi.format = format;
    vi.range = VK_WHOLE_SIZE;
    PV_VK_CHECK(vkCreateBufferView(ctx.device(), &vi, nullptr, &view_));
}

VulkanTexelView& VulkanTexelView::operator=(VulkanTexelView&& o) noexcept {
    if (this != &o) {
        release();
        std::swap(ctx_, o.ctx_);
        std::swap(view_, o.view_);
    }
    return *this;
}

void VulkanTexelView::release() {
    if (view_) vkDestroyBufferView(ctx_->device(), view_, nullptr);
    view_ = VK_NULL_HANDLE;
}

VulkanBuffer::~VulkanBuffer() { release(); }

VulkanBuffer::VulkanBuffer(VulkanBuffer&& o) noexcept { *this = std::move(o); }

VulkanBuffer& VulkanBuffer::operator=(VulkanBuffer&& o) noexcept {
    if (this != &o) {
        release();
        std::swap(ctx_, o.ctx_);
        std::swap(buffer_, o.buffer_);
        std::swap(memory_, o.memory_);
        std::swap(size_, o.size_);
        std::swap(map_, o.map_);
        std::swap(cached_, o.cached_);
        std::swap(what_, o.what_);
    }
    return *this;
}

void VulkanBuffer::release() {
    if (!ctx_) return;
    VkDevice dev = ctx_->device();
    if (map_) vkUnmapMemory(dev, memory_);
    if (buffer_) vkDestroyBuffer(dev, buffer_, nullptr);
    if (memory_) vkFreeMemory(dev, memory_, nullptr);
    map_ = nullptr;
    buffer_ = VK_NULL_HANDLE;
    memory_ = VK_NULL_HANDLE;
    size_ = 0;
}

VkDeviceAddress VulkanBuffer::address() const {
    VkBufferDeviceAddressInfo info{};
    info.sType = VK_STRUCTURE_TYPE_BUFFER_DEVICE_ADDRESS_INFO;
    info.buffer = buffer_;
    return vkGetBufferDeviceAddress(ctx_->device(), &info);
}

void VulkanBuffer::checkRange(VkDeviceSize bytes, VkDeviceSize offset) const {
    if (!buffer_ || offset > size_ || bytes > size_ - offset)
        throw Error("internal: " + formatBytes(bytes) + " at offset " + std::to_string(offset) + " overrun " + what_);
}

void VulkanBuffer::write(const void* src, VkDeviceSize bytes, VkDeviceSize offset) {
    checkRange(bytes, offset);
    if (bytes == 0) return;
    if (map_) {
        // Coherent memory: the next vkQueueSubmit makes host writes visible to the device.
        std::memcpy(static_cast<char*>(map_) + offset, src, std::size_t(bytes));
        return;
    }
    VulkanBuffer staging(*ctx_, std::min(bytes, kStagingChunk), 0, Memory::HostVisible, "the staging buffer for " + what_);
    for (VkDeviceSize done = 0; done < bytes;) {
        VkDeviceSize n = std::min(bytes - done, kStagingChunk);
        std::memcpy(staging.map_, static_cast<const char*>(src) + done, std::size_t(n));
        ctx_->submitAndWait([&](VkCommandBuffer cmd) {
            VkBufferCopy region{0, offset + done, n};
            vkCmdCopyBuffer(cmd, staging.buffer_, buffer_, 1, &region);
            // Pipeline barriers order all later submissions too, so shaders of the next dispatch see the copy.
            VkMemoryBarrier mb{};
            mb.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
            mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
            mb.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT |
                               VK_ACCESS_TRANSFER_WRITE_BIT;
            vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT,
                                 VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 1, &mb, 0, nullptr,
                                 0, nullptr);
        });
        done += n;
    }
}

void VulkanBuffer::writeRegions(const void* src, const std::vector<VkBufferCopy>& regions) {
    for (const VkBufferCopy& r : regions) checkRange(r.size, r.dstOffset);
    const char* from = static_cast<const char*>(src);
    if (map_) {
        for (const VkBufferCopy& r : regions) std::memcpy(static_cast<char*>(map_) + r.dstOffset, from + r.srcOffset, std::size_t(r.size));
        return;
    }
    VulkanBuffer staging;
    std::vector<VkBufferCopy> batch;
    VkDeviceSize used = 0;
    auto flush = [&] {
        if (batch.empty()) return;
        ctx_->submitAndWait([&](VkCommandBuffer cmd) {
            vkCmdCopyBuffer(cmd, staging.buffer_, buffer_, std::uint32_t(batch.size()), batch.data());
            VkMemoryBarrier mb{};
            mb.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
            mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
            mb.dstAccessMask = VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT;
            vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 1, &mb, 0,
                                 nullptr, 0, nullptr);
        });
        batch.clear();
        used = 0;
    };
    for (const VkBufferCopy& r : regions) {
        if (r.size > kStagingChunk) throw Error("internal: a scattered write region exceeds the staging chunk");
        if (used + r.size > kStagingChunk) flush();
        if (!staging) staging = VulkanBuffer(*ctx_, kStagingChunk, 0, Memory::HostVisible, "the staging buffer for " + what_);
        std::memcpy(static_cast<char*>(staging.map_) + used, from + r.srcOffset, std::size_t(r.size));
        batch.push_back(VkBufferCopy{used, r.dstOffset, r.size});
        used += r.size;
    }
    flush();
}

void VulkanBuffer::read(void* dst, VkDeviceSize bytes, VkDeviceSize offset) const {
    checkRange(bytes, offset);
    if (bytes == 0) return;
    if (map_ && cached_) {
        std::memcpy(dst, static_cast<const char*>(map_) + offset, std::size_t(bytes));
        return;
    }
    // Uncached (write-combined) mappings read at a crawl, so those are staged like unmappable memory.
    VulkanBuffer staging(*ctx_, std::min(bytes, kStagingChunk), 0, Memory::HostVisible, "the readback buffer for " + what_);
    for (VkDeviceSize done = 0; done < bytes;) {
        VkDeviceSize n = std::min(bytes - done, kStagingChunk);
        ctx_->submitAndWait([&](VkCommandBuffer cmd) {
            VkBufferCopy region{offset + done, 0, n};
            vkCmdCopyBuffer(cmd, buffer_, staging.buffer_, 1, &region);
            VkMemoryBarrier mb{};
            mb.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
            mb.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
            mb.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
            vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &mb, 0, nullptr, 0,
                                 nullptr);
        });
        std::memcpy(static_cast<char*>(dst) + done, staging.map_, std::size_t(n));
        done += n;
    }
}

}  // namespace pv
