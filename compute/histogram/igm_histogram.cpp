#include "compute/histogram/igm_histogram.hpp"

#include <algorithm>
#include <cmath>

#include <cstring>

#include <shaders/spirv.hpp>

#include "engine/gpu/barriers.hpp"

#include "engine/gpu/buffer.hpp"
#include "engine/gpu/compute_pipeline.hpp"
#include "engine/gpu/image3d.hpp"
#include "engine/render/gpu_volume.hpp"

namespace vistf {

namespace {

// normalised intensity = scale * level + offset over the volume's range, as the renderer.
std::array<float, 2> intensity_map(const VolumeRenderData& vol) {
    TransferFunction bins;
    bins.intensity_bins = 1;
    bins.rgba.assign(1, {0, 0, 0, 0});
    const TfRenderData t = prepare_tf(bins, vol, 1.0);
    return {static_cast<float>(static_cast<double>(t.map_scale) / vol.encoding.max_level), t.map_offset};
}

IgmHistogram empty_histogram(const VolumeRenderData& vol, int ni, int ng) {
    if (ni < 1 || ng < 1 || ni > 4096 || ng > 4096) throw std::invalid_argument("igm histogram: bins must be 1..4096");
    IgmHistogram h;
    h.intensity_bins = ni;
    h.gradient_bins = ng;
    h.intensity_range = vol.range;
    h.gradient_max = vol.gradient_max;
    h.counts.assign(static_cast<std::size_t>(ni) * ng, 0.0);
    return h;
}

struct Push {
    std::uint32_t dims[4];
    std::uint32_t bins[4];
    float map[4];
};
static_assert(sizeof(Push) == 48);

// The bin of voxel i, as igm_histogram.comp computes it.
std::size_t bin_of_voxel(const VolumeRenderData& vol, std::array<float, 2> map, std::size_t i, int ni, int ng) {
    const std::uint32_t q = level_at(vol.levels, vol.encoding.texel, i);
    const float intensity = std::clamp(static_cast<float>(q) * map[0] + map[1], 0.0f, 1.0f);
    const int bi = std::min(ni - 1, static_cast<int>(static_cast<std::uint32_t>(intensity * static_cast<float>(ni))));
    const float g = static_cast<float>(vol.gradient[4 * i + 3]) * (1.0f / 255.0f);
    const int bg = std::min(ng - 1, static_cast<int>(static_cast<std::uint32_t>(g * static_cast<float>(ng))));
    return static_cast<std::size_t>(bi + ni * bg);
}

}  // namespace

IgmHistogram igm_histogram_reference(const VolumeRenderData& vol, int ni, int ng) {
    IgmHistogram h = empty_histogram(vol, ni, ng);
    const auto map = intensity_map(vol);
    const std::size_t n = std::size_t{vol.dims[0]} * vol.dims[1] * vol.dims[2];
    for (std::size_t i = 0; i < n; ++i)
        if (vol.no_data.empty() || !vol.no_data[i]) h.counts[bin_of_voxel(vol, map, i, ni, ng)] += 1;
    return h;
}

IgmHistogram igm_histogram_gpu(const gpu::Context& ctx, const VolumeRenderData& vol, int ni, int ng) {
    return igm_histogram_gpu(DeviceVolume(ctx, vol), ni, ng);
}

IgmHistogram igm_histogram_gpu(const DeviceVolume& device_volume, int ni, int ng) {
    const gpu::Context& ctx = device_volume.context();
    const VolumeRenderData& vol = device_volume.data();
    IgmHistogram h = empty_histogram(vol, ni, ng);
    const auto map = intensity_map(vol);
    const GpuVolumeImages& images = device_volume.images(VolumeImageLayout::magnitude_only);
    const gpu::Image3D& volume = *images.levels;
    const gpu::Image3D& gradient = *images.gradient;
    const vk::raii::Sampler sampler = gpu::make_nearest_sampler(ctx);
    gpu::Buffer counts(ctx, h.counts.size() * 4, vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);  // atomics stay on the device; read back once
    constexpr std::uint32_t g[3] = {8, 8, 4};
    gpu::ComputePipeline pipeline(ctx, {.spirv = spirv::igm_histogram,
                                        .bindings = {vk::DescriptorType::eCombinedImageSampler, vk::DescriptorType::eCombinedImageSampler,
                                                     vk::DescriptorType::eStorageBuffer},
                                        .push_constant_bytes = sizeof(Push),
                                        .specialization = {g[0], g[1], g[2]},
                                        .max_sets = 1});
    const gpu::Resource res[] = {gpu::Resource::sampled_image(volume, *sampler), gpu::Resource::sampled_image(gradient, *sampler),
                                 gpu::Resource::storage_buffer(counts)};
    const vk::DescriptorSet set = pipeline.make_set(res);
    const Push push{{vol.dims[0], vol.dims[1], vol.dims[2], 0}, {static_cast<std::uint32_t>(ni), static_cast<std::uint32_t>(ng), 0, 0}, {map[0], map[1], 0, 0}};
    ctx.submit_and_wait([&](vk::CommandBuffer cmd) {
        gpu::barrier::clear_for_accumulation(cmd, counts.handle());
        pipeline.dispatch(cmd, set, {gpu::groups_for(vol.dims[0], g[0]), gpu::groups_for(vol.dims[1], g[1]), gpu::groups_for(vol.dims[2], g[2])}, push);
        gpu::barrier::compute_to_host(cmd);
    });
    const auto c = counts.download_vector<std::uint32_t>(h.counts.size());
    for (std::size_t i = 0; i < c.size(); ++i) h.counts[i] = c[i];
    // The kernel counts every voxel; voxels without data (their filled texels) are taken out here.
    if (!vol.no_data.empty())
        for (std::size_t i = 0; i < vol.no_data.size(); ++i)
            if (vol.no_data[i]) h.counts[bin_of_voxel(vol, map, i, ni, ng)] -= 1;
    return h;
}

IgmHistogram igm_histogram(const Volume& v, int intensity_bins, int gradient_bins, std::optional<double> gradient_max) {
    return igm_histogram_reference(prepare_volume(v, gradient_max), intensity_bins, gradient_bins);
}

io::Map2D log_map(const IgmHistogram& h) {
    io::Map2D m{h.intensity_bins, h.gradient_bins, std::vector<float>(h.counts.size())};
    for (std::size_t i = 0; i < h.counts.size(); ++i) m.values[i] = static_cast<float>(std::log1p(h.counts[i]));
    return m;
}

}  // namespace vistf
