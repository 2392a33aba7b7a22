#pragma once
// A compute shader plus its bindings, push constants and specialization constants — what
// Kompute calls an algorithm. Workgroup sizes are specialization constants 0, 1, 2 by
// convention (`layout(local_size_x_id = 0, ...)`); per-dispatch values are push constants.
#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/gpu/context.hpp"

namespace vistf::gpu {

class Buffer;
class Image3D;

/// One descriptor: a storage buffer, a sampled 3-D image or a storage 3-D image.
struct Resource {
    vk::DescriptorType type;
    vk::Buffer buffer{};
    vk::DeviceSize range = VK_WHOLE_SIZE;
    vk::ImageView view{};
    vk::Sampler sampler{};

    static Resource storage_buffer(const Buffer& b);
    static Resource sampled_image(const Image3D& image, vk::Sampler sampler);
    static Resource storage_image(const Image3D& image);
};

struct PipelineDesc {
    std::span<const std::uint32_t> spirv;
    std::vector<vk::DescriptorType> bindings;    ///< binding i has type bindings[i], set 0
    std::uint32_t push_constant_bytes = 0;
    std::vector<std::uint32_t> specialization;  ///< constant_id i takes specialization[i]
    std::uint32_t max_sets = 4;                  ///< descriptor sets make_set can hand out (0: none)
};

class ComputePipeline {
public:
    ComputePipeline(const Context& ctx, const PipelineDesc& desc);

    /// A descriptor set with `resources` in binding order (owned by this pipeline, for kernels
    /// whose resources never change; others allocate from a DescriptorArena).
    vk::DescriptorSet make_set(std::span<const Resource> resources);
    vk::DescriptorSetLayout set_layout() const { return *set_layout_; }
    const std::vector<vk::DescriptorType>& bindings() const { return bindings_; }

    /// Records bind + push + dispatch of `groups` workgroups.
    void dispatch(vk::CommandBuffer cmd, vk::DescriptorSet set, std::array<std::uint32_t, 3> groups,
                  std::span<const std::byte> push = {}) const;

    template <class Push>
    void dispatch(vk::CommandBuffer cmd, vk::DescriptorSet set, std::array<std::uint32_t, 3> groups, const Push& push) const {
        dispatch(cmd, set, groups, std::as_bytes(std::span(&push, 1)));
    }

    /// Records `count` invocations along x in groups of `group`, in runs within the device's
    /// workgroup-count limit; `set_first(push, first)` stores each run's first invocation in
    /// the push constants (the shader adds it to gl_GlobalInvocationID.x).
    template <class Push, class SetFirst>
    void dispatch_rows(vk::CommandBuffer cmd, vk::DescriptorSet set, std::size_t count, std::uint32_t group, Push push, SetFirst&& set_first) const {
        const std::size_t max_run = std::size_t{max_groups_x()} * group;
        for (std::size_t b = 0; b < count; b += max_run) {
            set_first(push, static_cast<std::uint32_t>(b));
            dispatch(cmd, set, {static_cast<std::uint32_t>((std::min(count - b, max_run) + group - 1) / group), 1, 1}, push);
        }
    }

private:
    std::uint32_t max_groups_x() const;
    const Context* ctx_;
    std::vector<vk::DescriptorType> bindings_;
    std::uint32_t push_bytes_;
    vk::raii::DescriptorSetLayout set_layout_{nullptr};
    vk::raii::PipelineLayout layout_{nullptr};
    vk::raii::Pipeline pipeline_{nullptr};
    vk::raii::DescriptorPool pool_{nullptr};
    std::vector<vk::raii::DescriptorSet> sets_;
};

/// Writes `resources` into `set`, binding i from resources[i]; throws std::invalid_argument
/// when they do not match `bindings`.
void write_set(const Context& ctx, vk::DescriptorSet set, const std::vector<vk::DescriptorType>& bindings, std::span<const Resource> resources);

/// Descriptor sets owned apart from pipelines: a front end that resizes its images or TF
/// drops every set with reset() and allocates new ones, keeping its compiled pipelines.
/// Grows by whole pools when one runs out.
class DescriptorArena {
public:
    /// `bindings`: the layout every set has; `sets_per_pool` how many one pool holds.
    DescriptorArena(const Context& ctx, std::vector<vk::DescriptorType> bindings, std::uint32_t sets_per_pool = 32);
    /// A set of `layout` (made for `bindings`) holding `resources`.
    vk::DescriptorSet allocate(vk::DescriptorSetLayout layout, std::span<const Resource> resources);
    /// Frees every set allocated so far (none may still be in use by the GPU).
    void reset();
    std::size_t pools() const { return pools_.size(); }

private:
    void add_pool();
    const Context* ctx_;
    std::vector<vk::DescriptorType> bindings_;
    std::uint32_t sets_per_pool_;
    std::vector<vk::raii::DescriptorPool> pools_;
    std::uint32_t used_in_last_ = 0;
};

/// Workgroups needed to cover `n` items with groups of `size`.
constexpr std::uint32_t groups_for(std::uint64_t n, std::uint32_t size) { return static_cast<std::uint32_t>((n + size - 1) / size); }

}  // namespace vistf::gpu
