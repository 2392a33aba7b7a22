#include "engine/gpu/compute_pipeline.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>

#include "engine/gpu/buffer.hpp"
#include "engine/gpu/image3d.hpp"

namespace vistf::gpu {

Resource Resource::storage_buffer(const Buffer& b) {
    return {.type = vk::DescriptorType::eStorageBuffer, .buffer = b.handle(), .range = b.size()};
}
Resource Resource::sampled_image(const Image3D& image, vk::Sampler sampler) {
    return {.type = vk::DescriptorType::eCombinedImageSampler, .view = image.view(), .sampler = sampler};
}
Resource Resource::storage_image(const Image3D& image) { return {.type = vk::DescriptorType::eStorageImage, .view = image.view()}; }

ComputePipeline::ComputePipeline(const Context& ctx, const PipelineDesc& desc)
    : ctx_(&ctx), bindings_(desc.bindings), push_bytes_(desc.push_constant_bytes) {
    std::vector<vk::DescriptorSetLayoutBinding> layout_bindings;
    std::map<vk::DescriptorType, std::uint32_t> counts;
    for (std::uint32_t i = 0; i < bindings_.size(); ++i) {
        layout_bindings.push_back({.binding = i, .descriptorType = bindings_[i], .descriptorCount = 1,
                                   .stageFlags = vk::ShaderStageFlagBits::eCompute});
        counts[bindings_[i]] += desc.max_sets;
    }
    set_layout_ = vk::raii::DescriptorSetLayout(ctx.device(), vk::DescriptorSetLayoutCreateInfo{
        .bindingCount = static_cast<std::uint32_t>(layout_bindings.size()), .pBindings = layout_bindings.data()});
    const vk::PushConstantRange push{.stageFlags = vk::ShaderStageFlagBits::eCompute, .offset = 0, .size = push_bytes_};
    const vk::DescriptorSetLayout set_layout = *set_layout_;
    layout_ = vk::raii::PipelineLayout(ctx.device(), vk::PipelineLayoutCreateInfo{
        .setLayoutCount = 1, .pSetLayouts = &set_layout,
        .pushConstantRangeCount = push_bytes_ ? 1u : 0u, .pPushConstantRanges = push_bytes_ ? &push : nullptr});

    const vk::raii::ShaderModule module(ctx.device(), vk::ShaderModuleCreateInfo{.codeSize = desc.spirv.size_bytes(), .pCode = desc.spirv.data()});
    std::vector<vk::SpecializationMapEntry> entries;
    for (std::uint32_t i = 0; i < desc.specialization.size(); ++i)
        entries.push_back({.constantID = i, .offset = i * 4, .size = 4});
    const vk::SpecializationInfo spec{.mapEntryCount = static_cast<std::uint32_t>(entries.size()), .pMapEntries = entries.data(),
                                      .dataSize = desc.specialization.size() * 4, .pData = desc.specialization.data()};
    const vk::ComputePipelineCreateInfo info{
        .stage = {.stage = vk::ShaderStageFlagBits::eCompute, .module = *module, .pName = "main",
                  .pSpecializationInfo = entries.empty() ? nullptr : &spec},
        .layout = *layout_};
    pipeline_ = vk::raii::Pipeline(ctx.device(), nullptr, info);

    std::vector<vk::DescriptorPoolSize> sizes;
    for (const auto& [type, n] : counts) sizes.push_back({.type = type, .descriptorCount = n});
    if (!sizes.empty() && desc.max_sets > 0)  // 0: every set comes from a DescriptorArena
        pool_ = vk::raii::DescriptorPool(ctx.device(), vk::DescriptorPoolCreateInfo{
            .flags = vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet, .maxSets = desc.max_sets,
            .poolSizeCount = static_cast<std::uint32_t>(sizes.size()), .pPoolSizes = sizes.data()});
}

vk::DescriptorSet ComputePipeline::make_set(std::span<const Resource> resources) {
    if (resources.size() != bindings_.size()) throw std::invalid_argument("ComputePipeline::make_set: wrong number of resources");
    const vk::DescriptorSetLayout layout = *set_layout_;
    vk::raii::DescriptorSets sets(ctx_->device(), vk::DescriptorSetAllocateInfo{.descriptorPool = *pool_, .descriptorSetCount = 1,
                                                                                .pSetLayouts = &layout});
    sets_.push_back(std::move(sets[0]));
    const vk::DescriptorSet set = *sets_.back();
    write_set(*ctx_, set, bindings_, resources);
    return set;
}

void write_set(const Context& ctx, vk::DescriptorSet set, const std::vector<vk::DescriptorType>& bindings, std::span<const Resource> resources) {
    if (resources.size() != bindings.size()) throw std::invalid_argument("write_set: wrong number of resources");
    std::vector<vk::DescriptorBufferInfo> buffers(resources.size());
    std::vector<vk::DescriptorImageInfo> images(resources.size());
    std::vector<vk::WriteDescriptorSet> writes;
    for (std::uint32_t i = 0; i < resources.size(); ++i) {
        const Resource& r = resources[i];
        if (r.type != bindings[i]) throw std::invalid_argument("write_set: resource type differs from binding " + std::to_string(i));
        vk::WriteDescriptorSet w{.dstSet = set, .dstBinding = i, .descriptorCount = 1, .descriptorType = r.type};
        if (r.type == vk::DescriptorType::eStorageBuffer || r.type == vk::DescriptorType::eUniformBuffer) {
            buffers[i] = vk::DescriptorBufferInfo{.buffer = r.buffer, .offset = 0, .range = r.range};
            w.pBufferInfo = &buffers[i];
        } else {
            images[i] = vk::DescriptorImageInfo{.sampler = r.sampler, .imageView = r.view, .imageLayout = vk::ImageLayout::eGeneral};
            w.pImageInfo = &images[i];
        }
        writes.push_back(w);
    }
    ctx.device().updateDescriptorSets(writes, {});
}

DescriptorArena::DescriptorArena(const Context& ctx, std::vector<vk::DescriptorType> bindings, std::uint32_t sets_per_pool)
    : ctx_(&ctx), bindings_(std::move(bindings)), sets_per_pool_(std::max<std::uint32_t>(1, sets_per_pool)) {}

void DescriptorArena::add_pool() {
    std::map<vk::DescriptorType, std::uint32_t> counts;
    for (const auto t : bindings_) counts[t] += sets_per_pool_;
    std::vector<vk::DescriptorPoolSize> sizes;
    for (const auto& [type, n] : counts) sizes.push_back({.type = type, .descriptorCount = n});
    pools_.emplace_back(ctx_->device(), vk::DescriptorPoolCreateInfo{.maxSets = sets_per_pool_,
                                                                     .poolSizeCount = static_cast<std::uint32_t>(sizes.size()),
                                                                     .pPoolSizes = sizes.data()});
    used_in_last_ = 0;
}

vk::DescriptorSet DescriptorArena::allocate(vk::DescriptorSetLayout layout, std::span<const Resource> resources) {
    if (pools_.empty() || used_in_last_ == sets_per_pool_) add_pool();
    // Sets are freed with their pool (reset), not one by one: the raw handle is what callers keep.
    const vk::DescriptorPool pool = *pools_.back();
    vk::DescriptorSet set{};
    const vk::DescriptorSetAllocateInfo info{.descriptorPool = pool, .descriptorSetCount = 1, .pSetLayouts = &layout};
    if ((*ctx_->device()).allocateDescriptorSets(&info, &set) != vk::Result::eSuccess) throw std::runtime_error("DescriptorArena: allocation failed");
    ++used_in_last_;
    write_set(*ctx_, set, bindings_, resources);
    return set;
}

void DescriptorArena::reset() {
    for (auto& p : pools_) p.reset();
    if (pools_.size() > 1) pools_.erase(pools_.begin() + 1, pools_.end());
    used_in_last_ = 0;
}

void ComputePipeline::dispatch(vk::CommandBuffer cmd, vk::DescriptorSet set, std::array<std::uint32_t, 3> groups,
                               std::span<const std::byte> push) const {
    if (push.size() != push_bytes_) throw std::invalid_argument("ComputePipeline::dispatch: push constant size mismatch");
    cmd.bindPipeline(vk::PipelineBindPoint::eCompute, *pipeline_);
    cmd.bindDescriptorSets(vk::PipelineBindPoint::eCompute, *layout_, 0, set, {});
    if (push_bytes_) cmd.pushConstants(*layout_, vk::ShaderStageFlagBits::eCompute, 0, static_cast<std::uint32_t>(push.size()), push.data());
    cmd.dispatch(groups[0], groups[1], groups[2]);
}

std::uint32_t ComputePipeline::max_groups_x() const { return ctx_->limits().maxComputeWorkGroupCount[0]; }

}  // namespace vistf::gpu
