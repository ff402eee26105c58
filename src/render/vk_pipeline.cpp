// Builds the compute pipeline from the SPIR-V embedded at build time (build/shaders/render_spv.cpp).
#include "render/vk_pipeline.h"

#include <cstdint>
#include <string>

#include "core/error.h"

#include "render/vk_check.h"
#include "shaders/shared/bindings.h"

namespace pv {
extern const std::uint32_t kRenderSpirv[];
extern const std::size_t kRenderSpirv_words;
}  // namespace pv

namespace pv {

namespace {
constexpr std::uint32_t kBindings[] = {PV_BINDING_MASK,  PV_BINDING_PAGES, PV_BINDING_FRAME,    PV_BINDING_PIXELS,
                                       PV_BINDING_STATS, PV_BINDING_STATE, PV_BINDING_REQUESTS, PV_BINDING_USAGE,
                                       PV_BINDING_POOL,  PV_BINDING_WAITING, PV_BINDING_COLORMAP};
constexpr bool isTexel(std::uint32_t binding) { return binding == PV_BINDING_MASK || binding == PV_BINDING_POOL; }
constexpr std::uint32_t kBindingCount = sizeof(kBindings) / sizeof(kBindings[0]);
}  // namespace

VulkanPipeline::VulkanPipeline(const VulkanContext& ctx) : ctx_(ctx) {
    VkDevice dev = ctx.device();
    try {
        VkShaderModuleCreateInfo mi{};
        mi.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
        mi.codeSize = kRenderSpirv_words * sizeof(std::uint32_t);
        mi.pCode = kRenderSpirv;
        PV_VK_CHECK(vkCreateShaderModule(dev, &mi, nullptr, &module_));

        VkDescriptorSetLayoutBinding b[kBindingCount]{};
        for (std::uint32_t i = 0; i < kBindingCount; ++i) {
            b[i].binding = kBindings[i];
            b[i].descriptorType = isTexel(kBindings[i]) ? VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
            b[i].descriptorCount = 1;
            b[i].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
        }
        VkDescriptorSetLayoutCreateInfo li{};
        li.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
        li.bindingCount = kBindingCount;
        li.pBindings = b;
        PV_VK_CHECK(vkCreateDescriptorSetLayout(dev, &li, nullptr, &setLayout_));

        VkPipelineLayoutCreateInfo pli{};
        pli.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
        pli.setLayoutCount = 1;
        pli.pSetLayouts = &setLayout_;
        PV_VK_CHECK(vkCreatePipelineLayout(dev, &pli, nullptr, &layout_));

        VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kBindingCount - 2}, {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, 2}};
        VkDescriptorPoolCreateInfo dpi{};
        dpi.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
        dpi.maxSets = 1;
        dpi.poolSizeCount = 2;
        dpi.pPoolSizes = sizes;
        PV_VK_CHECK(vkCreateDescriptorPool(dev, &dpi, nullptr, &descriptorPool_));
        VkDescriptorSetAllocateInfo ai{};
        ai.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
        ai.descriptorPool = descriptorPool_;
        ai.descriptorSetCount = 1;
        ai.pSetLayouts = &setLayout_;
        PV_VK_CHECK(vkAllocateDescriptorSets(dev, &ai, &set_));
    } catch (...) {
        destroy();
        throw;
    }
}

VulkanPipeline::~VulkanPipeline() { destroy(); }

void VulkanPipeline::destroy() {
    VkDevice dev = ctx_.device();
    if (descriptorPool_) vkDestroyDescriptorPool(dev, descriptorPool_, nullptr);  // frees the set with it
    for (auto& bySkip : pipelines_)
        for (auto& byPool : bySkip)
            for (auto& byLazy : byPool)
                for (VkPipeline& p : byLazy) {
                    if (p) vkDestroyPipeline(dev, p, nullptr);
                    p = VK_NULL_HANDLE;
                }
    if (layout_) vkDestroyPipelineLayout(dev, layout_, nullptr);
    if (setLayout_) vkDestroyDescriptorSetLayout(dev, setLayout_, nullptr);
    if (module_) vkDestroyShaderModule(dev, module_, nullptr);
    descriptorPool_ = VK_NULL_HANDLE;
    layout_ = VK_NULL_HANDLE;
    setLayout_ = VK_NULL_HANDLE;
    module_ = VK_NULL_HANDLE;
}

void VulkanPipeline::bind(const PipelineBuffers& b) {
    const VkBuffer buffers[kBindingCount] = {VK_NULL_HANDLE, b.pages,    b.frame, b.pixels, b.stats,
                                             b.state,        b.requests, b.usage, VK_NULL_HANDLE, b.waiting,
                                             b.colormap};
    VkDescriptorBufferInfo info[kBindingCount];
    VkWriteDescriptorSet w[kBindingCount]{};
    for (std::uint32_t i = 0; i < kBindingCount; ++i) {
        info[i] = VkDescriptorBufferInfo{buffers[i], 0, VK_WHOLE_SIZE};
        w[i].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
        w[i].dstSet = set_;
        w[i].dstBinding = kBindings[i];
        w[i].descriptorCount = 1;
        if (isTexel(kBindings[i])) {
            w[i].descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
            w[i].pTexelBufferView = kBindings[i] == PV_BINDING_MASK ? &b.mask : &b.poolTexels;
        } else {
            w[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
            w[i].pBufferInfo = &info[i];
        }
    }
    vkUpdateDescriptorSets(ctx_.device(), kBindingCount, w, 0, nullptr);
}

// Specialisation lets the compiler drop the paths a frame cannot take. Out-of-core support then costs in-core
// frames nothing, and the march of one skip mode carries no code of the others: that matters on lavapipe, which
// runs every branch it cannot prove uniform under an execution mask.
VkPipeline& VulkanPipeline::slot(bool paged, int skip, bool poolTexels, bool lazyReach) {
    if (skip < 0 || skip > 2) throw Error("internal: skip mode " + std::to_string(skip) + " has no pipeline");
    // In-core frames never page, so the lazy flag does not split their variants.
    return pipelines_[paged ? 1 : 0][skip][poolTexels ? 1 : 0][paged && lazyReach ? 1 : 0];
}

VkPipeline VulkanPipeline::variant(bool paged, int skip, bool poolTexels, bool lazyReach) {
    VkPipeline& p = slot(paged, skip, poolTexels, lazyReach);
    if (p) return p;
    // constant_id 0 PV_PAGED, 1 PV_SKIP_MODE, 2 PV_POOL_TEXELS, 3 PV_LAZY_REACH
    const std::int32_t values[4] = {paged ? 1 : 0, skip, poolTexels ? 1 : 0, paged && lazyReach ? 1 : 0};
    const VkSpecializationMapEntry entries[4] = {{0, 0, 4}, {1, 4, 4}, {2, 8, 4}, {3, 12, 4}};
    VkSpecializationInfo spec{};
    spec.mapEntryCount = 4;
    spec.pMapEntries = entries;
    spec.dataSize = sizeof values;
    spec.pData = values;
    VkComputePipelineCreateInfo ci{};
    ci.sType = VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO;
    // Row bands are dispatched with a base workgroup, so gl_GlobalInvocationID stays the pixel coordinate.
    ci.flags = VK_PIPELINE_CREATE_DISPATCH_BASE_BIT;
    ci.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
    ci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    ci.stage.module = module_;
    ci.stage.pName = "main";
    ci.stage.pSpecializationInfo = &spec;
    ci.layout = layout_;
    PV_VK_CHECK(vkCreateComputePipelines(ctx_.device(), VK_NULL_HANDLE, 1, &ci, nullptr, &p));
    return p;
}

bool VulkanPipeline::prepare(bool paged, int skip, bool poolTexels, bool lazyReach) {
    if (slot(paged, skip, poolTexels, lazyReach)) return false;
    variant(paged, skip, poolTexels, lazyReach);
    return true;
}

void VulkanPipeline::record(VkCommandBuffer cmd, bool paged, int skip, bool poolTexels, bool lazyReach) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, variant(paged, skip, poolTexels, lazyReach));
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &set_, 0, nullptr);
}

}  // namespace pv
