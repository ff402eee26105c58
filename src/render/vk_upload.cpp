// Uploading a data set to the Vulkan renderer: checks the mask grid, page table and pool agree, then copies.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstring>
#include <numeric>

#include "container/brick_codec.h"
#include "core/error.h"
#include "container/pvb_file.h"
#include "render/vk_check.h"
#include "render/vk_renderer_impl.h"

namespace pv {

namespace {

// render.comp indexes the pool with 32-bit float indices; staying below 2^31 keeps them clear of sign trouble.
constexpr std::uint64_t kMaxPoolFloats = std::uint64_t(1) << 31;
constexpr VkBufferUsageFlags kPoolUsage = VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;

// The leaf count the mask grid's tree records; throws unless the bytes hold a NanoVDB Mask grid at offset 0.
std::uint32_t maskLeafCount(const std::vector<std::uint8_t>& bytes) {
    if (bytes.size() < PNANOVDB_GRID_SIZE || bytes.size() % 4 != 0)
        throw Error("the mask grid is " + std::to_string(bytes.size()) + " bytes, not a NanoVDB grid");
    // Word-aligned copy: the vector's bytes need not be aligned for uint32 reads.
    std::vector<std::uint32_t> words(bytes.size() / 4);
    std::memcpy(words.data(), bytes.data(), bytes.size());
    pnanovdb_buf_t buf = pnanovdb_make_buf(words.data(), words.size());
    pnanovdb_grid_handle_t grid = {pnanovdb_address_null()};
    if (pnanovdb_grid_get_magic(buf, grid) != PNANOVDB_MAGIC_NUMBER) throw Error("the mask grid lacks the NanoVDB magic number");
    if (pnanovdb_grid_get_grid_type(buf, grid) != PNANOVDB_GRID_TYPE_MASK) throw Error("the topology grid is not a NanoVDB Mask grid");
    if (pnanovdb_grid_get_grid_size(buf, grid) > bytes.size()) throw Error("the mask grid is truncated");
    return pnanovdb_tree_get_node_count_leaf(buf, pnanovdb_grid_get_tree(buf, grid));
}

// The mask grid's leaf count, after the checks every upload makes.
std::uint32_t checkedMask(const std::vector<std::uint8_t>& maskGrid) {
    // PNanoVDB addresses the grid with 32-bit byte offsets; the descriptor limit is usually far lower anyway.
    if (maskGrid.size() >= (std::uint64_t(1) << 32)) throw Error("the mask grid exceeds the 4 GiB that PNanoVDB can address");
    return maskLeafCount(maskGrid);
}

void checkPoolFloats(std::uint64_t poolFloats) {
    if (poolFloats >= kMaxPoolFloats)
        throw Error("the brick pool (" + formatBytes(poolFloats * 4) + ") exceeds the " + formatBytes(kMaxPoolFloats * 4) +
                    " that render.comp's 32-bit indices reach");
}

// Creates the texel view of a new pool when it fits one texel buffer: render.comp then fetches bricks as texels
// (lavapipe gathers texels for all lanes at once but loads storage words lane by lane), else through the device
// address. Larger pools (GPU-sized in-core data) need no view.
void attachPoolView(VulkanRenderer::Impl& m, std::uint64_t poolFloats) {
    m.poolTexels = !m.forcePoolAddress && poolFloats <= m.ctx.limits().maxTexelBufferElements;
    m.poolView = VulkanTexelView(m.ctx, m.poolTexels ? m.pool : m.poolStub, VK_FORMAT_R32_SFLOAT);
    m.rebind = true;
}

// Replaces topology and page table, dropping all old data first so both versions never need device memory at
// once; the caller creates the pool next.
void replaceTopology(VulkanRenderer::Impl& m, const std::vector<std::uint8_t>& maskGrid, const std::vector<std::int32_t>& table) {
    const std::uint64_t maskTexels = maskGrid.size() / 4, texelLimit = m.ctx.limits().maxTexelBufferElements;
    if (maskTexels > texelLimit)
        throw Error("cannot bind the mask grid (" + formatBytes(maskGrid.size()) + ") as one texel buffer: this device's " +
                    "maxTexelBufferElements is " + std::to_string(texelLimit));
    checkDescriptorRange(m.ctx, table.size() * sizeof(std::int32_t), "the page table");
    m.maskView = VulkanTexelView();
    m.poolView = VulkanTexelView();
    m.mask = VulkanBuffer();
    m.pages = VulkanBuffer();
    m.pool = VulkanBuffer();
    m.rebind = true;
    const VkBufferUsageFlags storage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    // A texel buffer, not a storage buffer: lavapipe fetches texels for all lanes at once but loads storage words
    // lane by lane, and every sample of the march descends the topology.
    m.mask = VulkanBuffer(m.ctx, maskGrid.size(), VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, VulkanBuffer::Memory::DeviceLocal,
                          "the mask grid");
    m.mask.write(maskGrid.data(), maskGrid.size());
    m.maskView = VulkanTexelView(m.ctx, m.mask, VK_FORMAT_R32_UINT);
    m.pages = VulkanBuffer(m.ctx, table.size() * sizeof(std::int32_t), storage, VulkanBuffer::Memory::DeviceLocal,
                           "the page table");
    m.pages.write(table.data(), table.size() * sizeof(std::int32_t));
    m.uploaded += maskGrid.size() + table.size() * sizeof(std::int32_t);
}

}  // namespace

void VulkanRenderer::upload(const std::vector<std::uint8_t>& maskGrid, const std::vector<std::int32_t>& pageTable,
                            const float* pool, std::size_t poolFloats) {
    Impl& m = *impl_;
    const std::uint32_t leaves = checkedMask(maskGrid);
    if (pageTable.size() != leaves)
        throw Error("the page table has " + std::to_string(pageTable.size()) + " entries for " + std::to_string(leaves) + " leaves");
    if (poolFloats % std::size_t(kBrickFloats) != 0) throw Error("the brick pool is not a whole number of bricks");
    checkPoolFloats(poolFloats);
    const std::int64_t slots = std::int64_t(poolFloats / std::size_t(kBrickFloats));
    for (std::int32_t s : pageTable)
        if (s < -1 || s >= slots)
            throw Error("the page table names pool slot " + std::to_string(s) + " of " + std::to_string(slots));
    replaceTopology(m, maskGrid, pageTable);
    // The pool is no storage-buffer descriptor: render.comp reads it as texels when it fits one texel buffer, else
    // through its device address, so its size is not capped by maxStorageBufferRange (128 MiB on lavapipe).
    VulkanBuffer p(m.ctx, poolFloats * sizeof(float), kPoolUsage, VulkanBuffer::Memory::DeviceLocal, "the brick pool");
    p.write(pool, poolFloats * sizeof(float));
    m.uploaded += poolFloats * sizeof(float);
    m.pool = std::move(p);
    attachPoolView(m, poolFloats);
    m.paged = false;
    if (m.log)
        m.log("Vulkan upload: " + std::to_string(leaves) + " leaves, pool " + formatBytes(poolFloats * sizeof(float)) +
              (m.poolTexels ? " (read as texels)" : " (read through its device address)"));
}

void VulkanRenderer::uploadPaged(const std::vector<std::uint8_t>& maskGrid, std::size_t slots) {
    Impl& m = *impl_;
    const std::uint32_t leaves = checkedMask(maskGrid);
    if (slots == 0) throw Error("internal: an out-of-core pool needs slots");
    checkPoolFloats(std::uint64_t(slots) * kBrickFloats);
    checkDescriptorRange(m.ctx, VkDeviceSize(slots) * 4, "the usage marks");
    // Nothing is resident yet; one entry at least, since a buffer cannot be empty.
    replaceTopology(m, maskGrid, std::vector<std::int32_t>(std::max<std::uint32_t>(leaves, 1), -1));
    const VkBufferUsageFlags storage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    const VkDeviceSize tableBytes = m.pages.size();
    m.requests = VulkanBuffer(m.ctx, tableBytes, storage, VulkanBuffer::Memory::DeviceLocal, "the brick requests");
    m.usage = VulkanBuffer(m.ctx, VkDeviceSize(slots) * 4, storage, VulkanBuffer::Memory::DeviceLocal, "the usage marks");
    std::vector<std::uint32_t> zero(slots, 0);
    m.usage.write(zero.data(), VkDeviceSize(slots) * 4);
    m.uploaded += VkDeviceSize(slots) * 4;
    m.pool = VulkanBuffer(m.ctx, VkDeviceSize(slots) * kBrickFloats * sizeof(float), kPoolUsage,
                          VulkanBuffer::Memory::DeviceLocal, "the brick pool");
    attachPoolView(m, std::uint64_t(slots) * kBrickFloats);
    m.paged = true;
    if (m.log)
        m.log("Vulkan out-of-core: " + std::to_string(leaves) + " leaves, pool of " + std::to_string(slots) + " slots (" +
              formatBytes(std::uint64_t(slots) * kBrickFloats * sizeof(float)) + ")");
}

void uploadContainer(VulkanRenderer& r, const PvbFile& file) {
    const std::size_t leaves = file.leafCount();
    if (leaves > std::size_t(INT32_MAX)) throw Error("the container has more leaves than a page table can index");
    std::vector<float> pool(leaves * std::size_t(kBrickFloats));
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves), [&](const tbb::blocked_range<std::size_t>& range) {
        Brick b;
        for (std::size_t i = range.begin(); i != range.end(); ++i) {
            file.readBrick(i, b);
            std::copy(b.data.begin(), b.data.end(), pool.begin() + std::ptrdiff_t(i * std::size_t(kBrickFloats)));
        }
    });
    std::vector<std::int32_t> pages(leaves);
    std::iota(pages.begin(), pages.end(), 0);
    r.upload(file.maskBytes(), pages, pool.data(), pool.size());
}

}  // namespace pv
