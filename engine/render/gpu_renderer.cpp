#include "engine/render/gpu_renderer.hpp"

#include "engine/gpu/barriers.hpp"
#include "engine/io/payload.hpp"
#include "engine/render/device_volume.hpp"
#include "engine/render/exposure.hpp"
#include "engine/render/gpu_volume.hpp"

#include <cstring>
#include <stdexcept>

#include <shaders/spirv.hpp>

#include "engine/util/errors.hpp"

namespace vistf {

namespace {

constexpr std::uint32_t kGroup = 8;
constexpr std::uint32_t kMaxBatch = 8;  // images per submission

using DT = vk::DescriptorType;
// raycast.comp's bindings: params, levels, gradients, TF table, labels, label colours,
// opacity multiplier, occupancy, pixels, no-data mask.
const std::vector<DT> kBindings = {DT::eUniformBuffer,        DT::eCombinedImageSampler, DT::eCombinedImageSampler,
                                   DT::eStorageBuffer,        DT::eCombinedImageSampler, DT::eStorageBuffer,
                                   DT::eCombinedImageSampler, DT::eCombinedImageSampler, DT::eStorageBuffer,
                                   DT::eCombinedImageSampler};

template <class T>
std::span<const std::byte> bytes_of(const std::vector<T>& v) { return std::as_bytes(std::span(v)); }

}  // namespace

GpuRenderer::GpuRenderer(const gpu::Context& ctx, const VolumeRenderData& vol, bool x_pairs)
    : GpuRenderer(std::make_unique<DeviceVolume>(ctx, vol), x_pairs) {}

GpuRenderer::GpuRenderer(std::unique_ptr<DeviceVolume> owned, bool x_pairs) : GpuRenderer(*owned, x_pairs) { owned_ = std::move(owned); }

GpuRenderer::GpuRenderer(const DeviceVolume& device_volume, bool x_pairs) : GpuRenderer(device_volume, hooks_of(device_volume.data()), x_pairs) {}

GpuRenderer::GpuRenderer(const DeviceVolume& device_volume, const RenderHooks& hooks, bool x_pairs)
    : ctx_(device_volume.context()), dims_(device_volume.data().dims), sampler_(gpu::make_nearest_sampler(ctx_)), sets_(ctx_, kBindings, 4 * kMaxBatch) {
    const gpu::Context& ctx = ctx_;
    const VolumeRenderData& vol = device_volume.data();
    // x-paired texels halve the fetches per sample but double the memory: used when they fit.
    const bool pairs = x_pairs && device_volume.x_pairs_fit();
    pair_flag_ = pairs ? flag_x_pairs : 0u;
    const GpuVolumeImages& images = device_volume.images(pairs ? VolumeImageLayout::x_pairs : VolumeImageLayout::plain);
    volume_ = images.levels.get();
    gradient_ = images.gradient.get();
    no_data_ = images.no_data.get();
    // Hooks: real volumes when given, else 1-voxel placeholders (the shader's flags skip them).
    if (const LabelHook* labels = hooks.labels) {
        if (labels->ids.size() != std::size_t{vol.dims[0]} * vol.dims[1] * vol.dims[2]) throw std::invalid_argument("GpuRenderer: the label hook is not one id per voxel");
        labels_ = std::make_unique<gpu::Image3D>(ctx, vol.dims, vk::Format::eR16Uint);
        labels_->upload(bytes_of(labels->ids));
        label_table_ = std::make_unique<gpu::Buffer>(ctx, std::max<std::size_t>(16, labels->rgba.size() * 16),
                                                     vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);
        if (!labels->rgba.empty()) label_table_->upload(bytes_of(labels->rgba));
    } else {
        labels_ = std::make_unique<gpu::Image3D>(ctx, std::array<std::uint32_t, 3>{1, 1, 1}, vk::Format::eR16Uint);
        labels_->upload(std::as_bytes(std::span<const std::uint16_t>(std::array<std::uint16_t, 1>{0})));
        label_table_ = std::make_unique<gpu::Buffer>(ctx, 16, vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);
    }
    if (const std::vector<float>* multiplier = hooks.opacity_multiplier) {
        if (multiplier->size() != std::size_t{vol.dims[0]} * vol.dims[1] * vol.dims[2]) throw std::invalid_argument("GpuRenderer: the opacity multiplier is not one factor per voxel");
        multiplier_ = std::make_unique<gpu::Image3D>(ctx, vol.dims, vk::Format::eR32Sfloat);
        multiplier_->upload(bytes_of(*multiplier));
    } else {
        multiplier_ = std::make_unique<gpu::Image3D>(ctx, std::array<std::uint32_t, 3>{1, 1, 1}, vk::Format::eR32Sfloat);
        multiplier_->upload(std::as_bytes(std::span<const float>(std::array<float, 1>{1.0f})));
    }
    occupancy_ = std::make_unique<gpu::Image3D>(ctx, vol.blocks, vk::Format::eR8Uint);
}

void GpuRenderer::set_transfer_function(const TfRenderData& tf) {
    const std::size_t bytes = tf.table.size() * sizeof(float);
    if (!tf_ || tf_->size() != bytes) {
        tf_ = std::make_unique<gpu::Buffer>(ctx_, bytes, vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);
        drop_sets();  // they point at the old buffer; the pipelines stay
    }
    tf_->upload(bytes_of(tf.table));
    occupancy_->upload(bytes_of(tf.occupancy));
}

void GpuRenderer::ensure_targets(std::size_t count, std::uint32_t width, std::uint32_t height) {
    if (count > kMaxBatch) throw std::invalid_argument("GpuRenderer: at most 8 images per batch");
    // Each image is one storage buffer of float RGBA: a size the device cannot bind is the
    // caller's to change (lavapipe: 128 MiB, 2896 x 2896).
    const std::uint64_t pixel_bytes = std::uint64_t{width} * height * 16;
    if (pixel_bytes > ctx_.limits().maxStorageBufferRange)
        throw OptionError("{size} " + std::to_string(width) + "x" + std::to_string(height) + " needs a " + io::format_bytes(static_cast<double>(pixel_bytes)) +
                          " image buffer, more than " + literal_in_option_words(ctx_.device_name()) + " allows (maxStorageBufferRange " +
                          io::format_bytes(static_cast<double>(ctx_.limits().maxStorageBufferRange)) + ")");
    if (width != target_w_ || height != target_h_) {
        drop_sets();
        targets_.clear();
        target_w_ = width;
        target_h_ = height;
    }
    while (targets_.size() < count) {
        Target t;
        t.params = std::make_unique<gpu::Buffer>(ctx_, sizeof(RenderParams), vk::BufferUsageFlagBits::eUniformBuffer, gpu::MemoryUse::upload);
        t.pixels = std::make_unique<gpu::Buffer>(ctx_, std::size_t{width} * height * 16, vk::BufferUsageFlagBits::eStorageBuffer,
                                                 gpu::MemoryUse::device);  // written on the device, read back once
        targets_.push_back(std::move(t));
    }
}

void GpuRenderer::drop_sets() {
    // Every submission has completed (submit_and_wait), so no set is in use.
    for (Target& t : targets_) t.sets.clear();
    sets_.reset();
}

gpu::ComputePipeline& GpuRenderer::pipeline_for(std::uint32_t flags) {
    auto& p = pipelines_[flags];
    if (!p) {
        p = std::make_unique<gpu::ComputePipeline>(
            ctx_, gpu::PipelineDesc{.spirv = spirv::raycast, .bindings = kBindings, .specialization = {kGroup, kGroup, flags}, .max_sets = 0});
        ++pipelines_built_;
    }
    return *p;
}

vk::DescriptorSet GpuRenderer::set_for(std::size_t target, std::uint32_t flags) {
    Target& t = targets_[target];
    const auto it = t.sets.find(flags);
    if (it != t.sets.end()) return it->second;
    const gpu::Resource res[] = {
        {.type = DT::eUniformBuffer, .buffer = t.params->handle(), .range = sizeof(RenderParams)},
        gpu::Resource::sampled_image(*volume_, *sampler_),
        gpu::Resource::sampled_image(*gradient_, *sampler_),
        gpu::Resource::storage_buffer(*tf_),
        gpu::Resource::sampled_image(*labels_, *sampler_),
        gpu::Resource::storage_buffer(*label_table_),
        gpu::Resource::sampled_image(*multiplier_, *sampler_),
        gpu::Resource::sampled_image(*occupancy_, *sampler_),
        gpu::Resource::storage_buffer(*t.pixels),
        gpu::Resource::sampled_image(*no_data_, *sampler_),
    };
    return t.sets[flags] = sets_.allocate(pipeline_for(flags).set_layout(), res);
}

RgbaImage GpuRenderer::render(const RenderParams& params) { return std::move(render_batch({params})[0]); }

std::vector<RgbaImage> GpuRenderer::render_batch(const std::vector<RenderParams>& params) {
    if (!tf_) throw std::logic_error("GpuRenderer: set_transfer_function first");
    if (params.empty()) return {};
    const std::uint32_t w = params[0].image[0], h = params[0].image[1];
    for (const auto& p : params)
        if (p.image[0] != w || p.image[1] != h) throw std::invalid_argument("GpuRenderer: a batch must share one image size");
    std::vector<RgbaImage> out;
    for (std::size_t first = 0; first < params.size(); first += kMaxBatch) {
        const std::size_t n = std::min<std::size_t>(kMaxBatch, params.size() - first);
        ensure_targets(n, w, h);
        for (std::size_t i = 0; i < n; ++i) targets_[i].params->upload(std::as_bytes(std::span(&params[first + i], 1)));
        ctx_.submit_and_wait([&](vk::CommandBuffer cmd) {
            for (std::size_t i = 0; i < n; ++i) {
                const std::uint32_t flags = params[first + i].flags | pair_flag_;
                pipeline_for(flags).dispatch(cmd, set_for(i, flags), {gpu::groups_for(w, kGroup), gpu::groups_for(h, kGroup), 1});
            }
            gpu::barrier::compute_to_host(cmd);  // the host reads the pixels after the fence
        });
        for (std::size_t i = 0; i < n; ++i) {
            RgbaImage img;
            img.width = w;
            img.height = h;
            img.rgba = targets_[i].pixels->download_vector<float>(4 * std::size_t{w} * h);
            out.push_back(std::move(img));
        }
    }
    return out;
}

RgbaImage render_view(const gpu::Context& ctx, const VolumeRenderData& vol, const TransferFunction& tf, const RenderSettings& settings,
                      const CameraSpec& camera) {
    const TfRenderData tfd = prepare_tf(tf, vol, settings.step);
    GpuRenderer renderer(ctx, vol);
    renderer.set_transfer_function(tfd);
    std::vector<RgbaImage> image{renderer.render(make_render_params(make_camera(camera, vol.extent), for_exposure(settings), vol, tfd))};
    expose(image, settings.exposure, settings.background);
    return std::move(image[0]);
}

}  // namespace vistf
