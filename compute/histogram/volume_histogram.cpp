#include "compute/histogram/volume_histogram.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include <shaders/spirv.hpp>

#include "engine/gpu/buffer.hpp"
#include "engine/gpu/compute_pipeline.hpp"

namespace vistf {

namespace {

void check(const VolumeHistogramParams& p) {
    if (p.bins < 1 || p.bins > 4096) throw std::invalid_argument("volume histogram: bins must be 1..4096");
}

// Matches `Push` in shaders/volume_histogram.comp (std430 push-constant layout).
struct Push {
    std::uint32_t dims[3];
    std::uint32_t max_level;
};
static_assert(sizeof(Push) == 16);

constexpr std::array<std::uint32_t, 3> kGroup{8, 8, 4};

}  // namespace

std::vector<std::uint32_t> volume_histogram_reference(std::span<const std::byte> levels, const TextureEncoding& e,
                                                      const VolumeHistogramParams& params) {
    check(params);
    std::vector<std::uint32_t> counts(params.bins, 0);
    const std::uint64_t n_levels = std::uint64_t{e.max_level} + 1;
    auto add = [&](std::uint64_t q) { ++counts[std::min<std::uint64_t>(q * params.bins / n_levels, params.bins - 1)]; };
    if (e.texel == TextureEncoding::Texel::unorm8) {
        for (std::byte b : levels) add(static_cast<std::uint8_t>(b));
    } else {
        for (std::size_t i = 0; i + 1 < levels.size(); i += 2) {
            std::uint16_t q;
            std::memcpy(&q, levels.data() + i, 2);
            add(q);
        }
    }
    return counts;
}

std::vector<std::uint32_t> volume_histogram_gpu(const gpu::Context& ctx, const gpu::VolumeTexture& volume,
                                                const VolumeHistogramParams& params) {
    check(params);
    gpu::ComputePipeline pipeline(ctx, {.spirv = spirv::volume_histogram,
                                        .bindings = {vk::DescriptorType::eCombinedImageSampler, vk::DescriptorType::eStorageBuffer},
                                        .push_constant_bytes = sizeof(Push),
                                        .specialization = {kGroup[0], kGroup[1], kGroup[2], params.bins},
                                        .max_sets = 1});
    gpu::Buffer counts(ctx, params.bins * sizeof(std::uint32_t), vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::readback);
    // texelFetch ignores filtering, but a combined image sampler still needs a sampler.
    const vk::raii::Sampler sampler = gpu::make_linear_sampler(ctx);
    const gpu::Resource resources[] = {gpu::Resource::sampled_image(volume.image, *sampler), gpu::Resource::storage_buffer(counts)};
    const vk::DescriptorSet set = pipeline.make_set(resources);
    const auto ext = volume.image.extent();
    const Push push{{ext[0], ext[1], ext[2]}, volume.encoding.max_level};
    ctx.submit_and_wait([&](vk::CommandBuffer cmd) {
        cmd.fillBuffer(counts.handle(), 0, VK_WHOLE_SIZE, 0);
        // The clear must finish before the shader's atomics add to the counts.
        const vk::MemoryBarrier cleared{.srcAccessMask = vk::AccessFlagBits::eTransferWrite,
                                        .dstAccessMask = vk::AccessFlagBits::eShaderRead | vk::AccessFlagBits::eShaderWrite};
        cmd.pipelineBarrier(vk::PipelineStageFlagBits::eTransfer, vk::PipelineStageFlagBits::eComputeShader, {}, cleared, {}, {});
        pipeline.dispatch(cmd, set, {gpu::groups_for(ext[0], kGroup[0]), gpu::groups_for(ext[1], kGroup[1]), gpu::groups_for(ext[2], kGroup[2])},
                          push);
        // Shader writes must be visible to the host read after the fence.
        const vk::MemoryBarrier done{.srcAccessMask = vk::AccessFlagBits::eShaderWrite, .dstAccessMask = vk::AccessFlagBits::eHostRead};
        cmd.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader, vk::PipelineStageFlagBits::eHost, {}, done, {}, {});
    });
    return counts.download_vector<std::uint32_t>(params.bins);
}

}  // namespace vistf
