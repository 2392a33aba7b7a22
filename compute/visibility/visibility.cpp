#include "compute/visibility/visibility.hpp"
#if VISTF_HAS_CUDA
#include "compute/visibility/replay_cuda.hpp"
#include "engine/gpu/cuda_device.hpp"
#endif

#include <cmath>
#include <optional>

#include <shaders/spirv.hpp>

#include "engine/gpu/barriers.hpp"
#include "engine/gpu/image3d.hpp"
#include "engine/render/gpu_volume.hpp"
#include "engine/render/reference_sampling.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/parallel.hpp"

namespace vistf {

namespace {

constexpr std::uint32_t kGroup = 8;
constexpr std::uint32_t kReplayGroup = 64;

}  // namespace

std::vector<CameraSpec> visibility_cameras(int count) {
    std::vector<CameraSpec> cams;
    if (count == 6) {
        for (const auto& v : axis_view_names()) {
            CameraSpec c;
            c.orthographic = true;
            c.axis_view = v;
            cams.push_back(c);
        }
        return cams;
    }
    const double golden = M_PI * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < count; ++i) {
        const double z = 1.0 - 2.0 * (i + 0.5) / count;
        CameraSpec c;
        c.orthographic = true;
        c.elevation_deg = std::asin(z) * 180.0 / M_PI;
        c.azimuth_deg = std::fmod(i * golden * 180.0 / M_PI, 360.0);
        cams.push_back(c);
    }
    return cams;
}

void validate(const VisibilityParams& vp) {
    if (vp.views < 1 || vp.views > 1000) throw InvalidParameter("views", vp.views, "1..1000");
    if (!(vp.step > 0 && vp.step <= 16)) throw InvalidParameter("step", vp.step, "(0, 16] voxels");
    if (vp.image > 4096) throw InvalidParameter("rays", vp.image, "0..4096 per view side (0: automatic)");
    if (vp.intensity_bins < 1 || vp.intensity_bins > 4096 || vp.gradient_bins < 1 || vp.gradient_bins > 4096)
        throw InvalidParameter("bins", std::to_string(vp.intensity_bins) + "x" + std::to_string(vp.gradient_bins), "1..4096 per axis");
    if (!(vp.early_termination > 0 && vp.early_termination <= 1)) throw InvalidParameter("early-termination", vp.early_termination, "(0, 1]");
}

std::vector<RenderParams> visibility_params(const VolumeRenderData& vol, const VisibilityParams& vp) {
    validate(vp);
    RenderSettings s;
    const std::uint32_t largest = std::max({vol.dims[0], vol.dims[1], vol.dims[2]});
    s.width = s.height = vp.image ? vp.image : std::min<std::uint32_t>(kDefaultRaysPerSide, largest);
    s.step = vp.step;
    s.shading = false;
    s.jitter = vp.jitter;
    s.seed = vp.seed;
    s.skipping = false;
    s.early_termination = vp.early_termination;
    // The bins: intensity over the volume's range, gradient over [0, gradient_max].
    TransferFunction tf;
    tf.intensity_bins = vp.intensity_bins;
    tf.gradient_bins = vp.gradient_bins;
    tf.rgba.assign(tf.bin_count(), {0, 0, 0, 0});
    const TfRenderData bins = prepare_tf(tf, vol, vp.step);
    std::vector<RenderParams> out;
    for (const auto& cam : visibility_cameras(vp.views)) {
        RenderParams p = make_render_params(make_camera(cam, vol.extent), s, vol, bins);
        p.flags = (vp.jitter ? static_cast<std::uint32_t>(flag_jitter) : 0u) | (vol.no_data.empty() ? 0u : static_cast<std::uint32_t>(flag_no_data));
        out.push_back(p);
    }
    return out;
}

VisibilityBins visibility_reference(const VolumeRenderData& vol, const std::vector<float>& corrected, const std::vector<RenderParams>& views,
                                    const LabelBins& labels) {
    using namespace reference;
    const std::uint32_t ni = views.at(0).intensity_bins, ng = views[0].gradient_bins;
    if (corrected.size() != std::size_t{ni} * ng) throw std::invalid_argument("visibility_reference: opacity table size");
    const std::vector<std::uint16_t>* label_ids = labels.ids;
    if (label_ids && (label_ids->size() != std::size_t{vol.dims[0]} * vol.dims[1] * vol.dims[2] || ng != 1))
        throw std::invalid_argument("visibility_reference: one label id per voxel, one gradient bin");
    const Sampler sampler(vol);
    const unsigned threads = worker_count();
    // Per-thread fixed-point sums, added at the end: integer sums, so order does not matter.
    std::vector<std::vector<std::uint64_t>> e(threads, std::vector<std::uint64_t>(corrected.size()));
    on_each_worker(threads, [&](unsigned t, unsigned) {
            for (std::size_t view = 0; view < views.size(); ++view) {
                const RenderParams& p = views[view];
                for (std::uint32_t py = t; py < p.image[1]; py += threads)
                    for (std::uint32_t px = 0; px < p.image[0]; ++px) {
                        const VoxelRay ray = voxel_ray(p, px, py, p.seed + static_cast<std::uint32_t>(view));
                        if (!ray.hit) continue;
                        const float step = ray.step, t_start = ray.t_start, t_far = ray.t_far;
                        const V3 o_v = ray.o_v, d_v = ray.d_v;
                        float acc = 0;
                        for (std::uint32_t k = 0;; ++k) {
                            const float tt = t_start + static_cast<float>(k) * step;
                            if (tt > t_far - kExitMargin * step) break;
                            const V3 v = o_v + d_v * tt;
                            // No data: opacity 0 and the extra bin the kernels drop, so acc is unchanged.
                            if ((p.flags & flag_no_data) && sampler.no_data(v)) continue;
                            std::size_t bin = 0;
                            if (label_ids) {  // the label, as the renderer's label hook looks it up
                                const std::uint16_t id = labels.smooth ? sampler.smooth_label(*label_ids, v) : (*label_ids)[sampler.nearest(v)];
                                bin = std::min<std::size_t>(id, ni - 1);
                            } else {
                                const float intensity = std::clamp(sampler.trilinear_level(v) * p.level_scale + p.level_offset, 0.0f, 1.0f);
                                const std::uint32_t bi = std::min(static_cast<std::uint32_t>(intensity * static_cast<float>(ni)), ni - 1);
                                std::uint32_t bg = 0;
                                if (ng > 1) bg = std::min(static_cast<std::uint32_t>(sampler.trilinear_gradient(v)[3] * static_cast<float>(ng)), ng - 1);
                                bin = bi + std::size_t{ni} * bg;
                            }
                            const float transparency = 1.0f - acc;
                            const float alpha = corrected[bin];
                            e[t][bin] += to_fixed(transparency);
                            acc += transparency * alpha;
                            if (acc >= p.termination_opacity) break;
                        }
                    }
            }
    });
    VisibilityBins out;
    out.intensity_bins = ni;
    out.gradient_bins = ng;
    out.vis.assign(corrected.size(), 0.0);
    out.e.assign(corrected.size(), 0.0);
    for (std::size_t b = 0; b < corrected.size(); ++b) {
        std::uint64_t se = 0;
        for (unsigned t = 0; t < threads; ++t) se += e[t][b];
        out.e[b] = static_cast<double>(se) / kFixedOne;
        out.vis[b] = corrected[b] * out.e[b];  // every sample of bin b has opacity corrected[b]
    }
    return out;
}

GpuVisibility::GpuVisibility(const gpu::Context& ctx, const VolumeRenderData& vol, const VisibilityParams& params)
    : GpuVisibility(std::make_unique<DeviceVolume>(ctx, vol), params) {}

GpuVisibility::GpuVisibility(std::unique_ptr<DeviceVolume> owned, const VisibilityParams& params) : GpuVisibility(*owned, params) {
    owned_ = std::move(owned);
}

GpuVisibility::GpuVisibility(const DeviceVolume& device_volume, const VisibilityParams& params, const LabelBins& labels)
    : ctx_(device_volume.context()), params_(params), views_(visibility_params(device_volume.data(), params)) {
    const gpu::Context& ctx = ctx_;
    const VolumeRenderData& vol = device_volume.data();
    const double diagonal_mm = std::sqrt(vol.extent[0] * vol.extent[0] + vol.extent[1] * vol.extent[1] + vol.extent[2] * vol.extent[2]);
    max_samples_per_ray_ = static_cast<std::uint64_t>(diagonal_mm / (params.step * vol.min_spacing())) + 4;
    const GpuVolumeImages& images = device_volume.images(VolumeImageLayout::magnitude_only);
    volume_ = images.levels.get();
    gradient_ = images.gradient.get();
    no_data_ = images.no_data.get();
    no_data_flag_ = vol.no_data.empty() ? 0u : 1u;
    if (const std::vector<std::uint16_t>* label_ids = labels.ids) {
        if (label_ids->size() != std::size_t{vol.dims[0]} * vol.dims[1] * vol.dims[2] || params.gradient_bins != 1)
            throw std::invalid_argument("GpuVisibility: one label id per voxel, one gradient bin");
        labels_ = std::make_unique<gpu::Image3D>(ctx, vol.dims, vk::Format::eR16Uint);
        labels_->upload(std::as_bytes(std::span(*label_ids)));
        label_flag_ = labels.smooth ? 2 : 1;
    } else {
        labels_ = std::make_unique<gpu::Image3D>(ctx, std::array<std::uint32_t, 3>{1, 1, 1}, vk::Format::eR16Uint);
        labels_->upload(std::as_bytes(std::span<const std::uint16_t>(std::array<std::uint16_t, 1>{0})));
    }
    sampler_ = gpu::make_nearest_sampler(ctx);
    // One more bin than the TF's: samples without data fall there, with opacity 0 (dropped).
    const std::size_t bins = std::size_t{params.intensity_bins} * params.gradient_bins + 1;
    views_buf_ = std::make_unique<gpu::Buffer>(ctx, views_.size() * sizeof(RenderParams), vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);
    views_buf_->upload(std::as_bytes(std::span(views_)));
    opacity_ = std::make_unique<gpu::Buffer>(ctx, bins * sizeof(float), vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::upload);
    const std::vector<float> zeros(bins, 0.0f);
    opacity_->upload(std::as_bytes(std::span(zeros)));  // compute() rewrites all but the no-data bin
    sums_ = std::make_unique<gpu::Buffer>(ctx, bins * 8, vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);  // atomics stay on the device; read back once
    using DT = vk::DescriptorType;
    pipeline_ = std::make_unique<gpu::ComputePipeline>(
        ctx, gpu::PipelineDesc{.spirv = spirv::visibility,
                               .bindings = {DT::eStorageBuffer, DT::eCombinedImageSampler, DT::eCombinedImageSampler, DT::eStorageBuffer, DT::eStorageBuffer,
                                            DT::eCombinedImageSampler, DT::eCombinedImageSampler},
                               .specialization = {kGroup, kGroup, 0, no_data_flag_, label_flag_},
                               .max_sets = 1});
    const gpu::Resource res[] = {gpu::Resource::storage_buffer(*views_buf_), gpu::Resource::sampled_image(*volume_, *sampler_),
                                 gpu::Resource::sampled_image(*gradient_, *sampler_), gpu::Resource::storage_buffer(*opacity_),
                                 gpu::Resource::storage_buffer(*sums_), gpu::Resource::sampled_image(*no_data_, *sampler_),
                                 gpu::Resource::sampled_image(*labels_, *sampler_)};
    set_ = pipeline_->make_set(res);
}

bool GpuVisibility::record_runs() {
    using DT = vk::DescriptorType;
    constexpr std::uint64_t kBlockBytes = 16 * 4, kRunsPerBlock = 15;  // as visibility_runs.comp
    const std::uint32_t w = views_[0].image[0], h = views_[0].image[1];
    const std::uint32_t view_count = static_cast<std::uint32_t>(views_.size());
    const std::uint64_t per_view = std::uint64_t{w} * h;
    // Runs may take half the device heap (lavapipe reports 2 GiB); beyond that we march.
    const vk::DeviceSize device_limit = std::min<vk::DeviceSize>(ctx_.limits().maxStorageBufferRange, ctx_.max_allocation()),
                         budget = ctx_.device_memory_budget() / 2;
    const vk::DeviceSize limit = params_.run_buffer_bytes ? std::min<vk::DeviceSize>(params_.run_buffer_bytes, device_limit) : device_limit;
    const std::uint64_t max_dispatch_rays = std::uint64_t{ctx_.limits().maxComputeWorkGroupCount[0]} * kReplayGroup;
    if (per_view * 4 > device_limit || per_view > max_dispatch_rays) return false;
    // A run stores its bin in 16 bits (visibility_runs.comp), the no-data bin included.
    if (std::size_t{params_.intensity_bins} * params_.gradient_bins + 1 > 65536) return false;
    // A group's block pool: at most one buffer, and no more than every sample as its own run.
    const std::uint64_t samples_per_ray = max_samples_per_ray_;
    auto pool_blocks = [&](std::uint32_t views) {
        const std::uint64_t bound = views * per_view * (1 + samples_per_ray / kRunsPerBlock + 1);
        return std::max<std::uint64_t>(1, std::min<std::uint64_t>(bound, std::min(limit, budget) / kBlockBytes));
    };

    // The first pass records the views in groups whose ray heads fit one buffer and one
    // dispatch (usually all views at once), compositing every view on the way.
    const std::uint32_t group = static_cast<std::uint32_t>(std::min<std::uint64_t>(view_count, std::max<std::uint64_t>(1, std::min(limit / (per_view * 4), max_dispatch_rays / per_view))));
    const std::uint32_t groups = (view_count + group - 1) / group;
    // The first pass also accumulates e for the current opacity table; re-recordings do not.
    auto recorder = [&](std::uint32_t accumulate) {
        return gpu::ComputePipeline(ctx_, gpu::PipelineDesc{.spirv = spirv::visibility_runs,
                                                            .bindings = {DT::eStorageBuffer, DT::eCombinedImageSampler, DT::eCombinedImageSampler, DT::eStorageBuffer,
                                                                         DT::eStorageBuffer, DT::eStorageBuffer, DT::eStorageBuffer, DT::eStorageBuffer,
                                                                         DT::eCombinedImageSampler, DT::eCombinedImageSampler},
                                                            .push_constant_bytes = 4,
                                                            .specialization = {kGroup, kGroup, accumulate, no_data_flag_, label_flag_},
                                                            .max_sets = accumulate ? groups : view_count});
    };
    gpu::ComputePipeline first_recorder = recorder(1);
    std::optional<gpu::ComputePipeline> re_recorder;
    gpu::Buffer pool(ctx_, (4 + view_count) * 4, vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);  // atomics stay on the device; read back once
    // Records views [first, first + count) into a new chunk; false when its pool overflowed.
    // `view_runs` receives every view's run count either way.
    std::vector<std::uint32_t> view_runs(view_count, 0);
    auto record = [&](gpu::ComputePipeline& pipe, std::uint32_t first, std::uint32_t count, RunChunk& chunk, bool clear_sums) {
        const std::uint64_t blocks = pool_blocks(count);
        chunk = {first, count, nullptr, nullptr, 0, {}};
        chunk.heads = std::make_unique<gpu::Buffer>(ctx_, count * per_view * 4, vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);
        chunk.runs = std::make_unique<gpu::Buffer>(ctx_, blocks * kBlockBytes, vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);
        std::vector<std::uint32_t> header(4 + view_count, 0);
        header[1] = static_cast<std::uint32_t>(blocks);
        pool.upload(std::as_bytes(std::span(header)));
        const gpu::Resource res[] = {gpu::Resource::storage_buffer(*views_buf_), gpu::Resource::sampled_image(*volume_, *sampler_),
                                     gpu::Resource::sampled_image(*gradient_, *sampler_), gpu::Resource::storage_buffer(*chunk.heads),
                                     gpu::Resource::storage_buffer(*chunk.runs), gpu::Resource::storage_buffer(pool),
                                     gpu::Resource::storage_buffer(*opacity_), gpu::Resource::storage_buffer(*sums_),
                                     gpu::Resource::sampled_image(*no_data_, *sampler_), gpu::Resource::sampled_image(*labels_, *sampler_)};
        const vk::DescriptorSet set = pipe.make_set(res);
        ctx_.submit_and_wait([&](vk::CommandBuffer cmd) {
            if (clear_sums) gpu::barrier::clear_for_accumulation(cmd, sums_->handle());
            pipe.dispatch(cmd, set, {gpu::groups_for(w, kGroup), gpu::groups_for(h, kGroup), count}, first);
            gpu::barrier::compute_to_host(cmd);
        });
        const auto got = pool.download_vector<std::uint32_t>(4 + view_count);
        for (std::uint32_t v = first; v < first + count; ++v) view_runs[v] = got[4 + v];
        chunk.used_blocks = std::min<std::uint64_t>(got[0], blocks);
        return got[2] == 0;
    };
    // Usually the first pass's groups hold every view's runs. Otherwise the run counts it
    // returned say how to group the views so that each group's runs fit one buffer; one more
    // pass per group. The first pass composites all views: its sums are complete even when a
    // pool overflowed.
    chunks_.resize(groups);
    bool fitted = true;
    for (std::uint32_t g = 0; g < groups; ++g)
        fitted = record(first_recorder, g * group, std::min(group, view_count - g * group), chunks_[g], g == 0) && fitted;
    if (!fitted) {
        chunks_.clear();
        std::uint64_t total = 0, chunk_need = 0;  // blocks: all chunks, the last chunk
        for (std::uint32_t v = 0; v < view_count; ++v) {
            const std::uint64_t need = view_runs[v] / kRunsPerBlock + per_view + 1;  // blocks, at worst one partial block per ray
            total += need;
            if (need > pool_blocks(1) || total * kBlockBytes > budget) {  // too large for replay: keep marching
                chunks_.clear();
                return true;
            }
            if (chunks_.empty() || (chunks_.back().views + 1) * per_view > max_dispatch_rays ||
                (chunks_.back().views + 1) * per_view * 4 > limit || chunk_need + need > pool_blocks(chunks_.back().views + 1)) {
                chunks_.push_back({v, 0, nullptr, nullptr, 0, {}});
                chunk_need = 0;
            }
            ++chunks_.back().views;
            chunk_need += need;
        }
        re_recorder.emplace(recorder(0));
        for (RunChunk& chunk : chunks_)
            if (!record(*re_recorder, chunk.first_view, chunk.views, chunk, false)) throw DeviceError("visibility: the ray-run pool overflowed after planning (internal error)");
    }
    recorded_runs_ = 0;
    for (std::uint32_t v = 0; v < view_count; ++v) recorded_runs_ += view_runs[v];
    if (params_.backend == Backend::cuda) {
        move_runs_to_cuda();
        return true;
    }
    const bool on_host = params_.replay_on == VisibilityParams::ReplayOn::host ||
                         (params_.replay_on == VisibilityParams::ReplayOn::automatic && ctx_.is_cpu_device());
    if (on_host) {
        move_runs_to_host();
        return true;
    }
    replay_ = std::make_unique<gpu::ComputePipeline>(
        ctx_, gpu::PipelineDesc{.spirv = spirv::visibility_replay,
                                .bindings = {DT::eStorageBuffer, DT::eStorageBuffer, DT::eStorageBuffer, DT::eStorageBuffer, DT::eStorageBuffer},
                                .push_constant_bytes = 12,
                                .specialization = {kReplayGroup},
                                .max_sets = static_cast<std::uint32_t>(chunks_.size())});
    for (RunChunk& chunk : chunks_) {
        const gpu::Resource res[] = {gpu::Resource::storage_buffer(*views_buf_), gpu::Resource::storage_buffer(*chunk.heads), gpu::Resource::storage_buffer(*chunk.runs),
                                     gpu::Resource::storage_buffer(*opacity_), gpu::Resource::storage_buffer(*sums_)};
        chunk.set = replay_->make_set(res);
    }
    return true;
}

namespace {

// `count` words of `buffer`: read in place where the host maps it (a CPU driver's memory), so
// that the runs, hundreds of MB on a large series, are not copied once more before they are
// laid out; else downloaded into `copy`.
std::span<const std::uint32_t> words_of(const gpu::Buffer& buffer, std::size_t count, std::vector<std::uint32_t>& copy) {
    if (const auto in_place = buffer.read_in_place(); in_place.size() >= count * 4) return {reinterpret_cast<const std::uint32_t*>(in_place.data()), count};
    copy = buffer.download_vector<std::uint32_t>(count);
    return copy;
}

}  // namespace

void GpuVisibility::move_runs_to_host() {
    const std::uint64_t per_view = std::uint64_t{views_[0].image[0]} * views_[0].image[1];
    host_runs_.clear();
    for (RunChunk& chunk : chunks_) {
        std::vector<std::uint32_t> heads, blocks;  // only where the buffers are not mapped
        host_runs_.push_back(flatten_runs(chunk.first_view, chunk.views, words_of(*chunk.heads, chunk.views * per_view, heads),
                                          words_of(*chunk.runs, chunk.used_blocks * 16, blocks)));
        chunk.heads.reset();  // the device copies are not needed again
        chunk.runs.reset();
    }
}

void GpuVisibility::move_runs_to_cuda() {
#if VISTF_HAS_CUDA
    gpu::use_cuda_device_of(ctx_);  // the runs go to the Vulkan device's GPU, where CUDA has it
    const std::uint64_t per_view = std::uint64_t{views_[0].image[0]} * views_[0].image[1];
    for (RunChunk& chunk : chunks_) {
        std::vector<std::uint32_t> heads, blocks;  // only where the buffers are not mapped
        std::vector<float> termination;
        for (std::uint32_t v = 0; v < chunk.views; ++v) termination.push_back(views_[chunk.first_view + v].termination_opacity);
        cuda_runs_.push_back(std::make_shared<cuda::CudaReplay>(words_of(*chunk.heads, chunk.views * per_view, heads),
                                                                words_of(*chunk.runs, chunk.used_blocks * 16, blocks), termination,
                                                                static_cast<std::uint32_t>(per_view)));
        chunk.heads.reset();  // the Vulkan copies are not needed again
        chunk.runs.reset();
    }
#else
    throw DeviceError("visibility replay on CUDA: " + cuda_unavailable_reason());
#endif
}

VisibilityBins GpuVisibility::compute(const std::vector<float>& corrected) {
    const std::size_t bins = std::size_t{params_.intensity_bins} * params_.gradient_bins;
    if (corrected.size() != bins) throw std::invalid_argument("GpuVisibility: opacity table size");
    // The device's kernels read the table from its buffer (the no-data bin after it stays 0);
    // the host's and CUDA's replays take it as it is.
    if (host_runs_.empty() && cuda_runs_.empty()) opacity_->upload(std::as_bytes(std::span(corrected)));
    const std::uint32_t w = views_[0].image[0], h = views_[0].image[1];
    const auto device_sums = [&] {
        const auto raw = sums_->download_vector<std::uint32_t>(2 * bins);
        std::vector<std::uint64_t> s(bins);
        for (std::size_t b = 0; b < bins; ++b) s[b] = (std::uint64_t{raw[2 * b + 1]} << 32) | raw[2 * b];
        return s;
    };
    bool accumulated = false;  // the first call records the runs, with this table's sums on the way
    if (params_.replay && !recording_tried_) {
        recording_tried_ = true;
        accumulated = record_runs();
    }
    std::vector<std::uint64_t> fixed;  // e per bin, 2^-24 fixed point
    if (accumulated) {
        fixed = device_sums();
    } else if (!host_runs_.empty()) {
        std::vector<float> opacity = corrected;
        opacity.push_back(0.0f);  // the no-data bin
        fixed = replay_runs_on_host(host_runs_, views_, w * h, opacity);
    } else if (!cuda_runs_.empty()) {
#if VISTF_HAS_CUDA
        std::vector<float> opacity = corrected;
        opacity.push_back(0.0f);  // the no-data bin
        fixed.assign(opacity.size(), 0);
        for (const auto& chunk : cuda_runs_) chunk->add(opacity, fixed.data());  // integer sums: any order
#endif
    } else {
        if (!evaluate_) {
            // The same dispatches for every opacity table (only the table's contents change):
            // recorded once, submitted again for each evaluation of the Newton loop.
            evaluate_ = std::make_unique<gpu::Sequence>(ctx_);
            evaluate_->record([&](vk::CommandBuffer cmd) {
                gpu::barrier::clear_for_accumulation(cmd, sums_->handle());
                if (replay_) {  // one invocation per ray, one dispatch per chunk of views (the atomics commute)
                    for (const RunChunk& chunk : chunks_) {
                        const std::uint32_t push[3] = {chunk.views * w * h, w * h, chunk.first_view};
                        replay_->dispatch(cmd, chunk.set, {gpu::groups_for(std::uint64_t{push[0]}, kReplayGroup), 1, 1}, push);
                    }
                } else {  // all views in one dispatch: z is the view
                    pipeline_->dispatch(cmd, set_, {gpu::groups_for(w, kGroup), gpu::groups_for(h, kGroup), static_cast<std::uint32_t>(views_.size())});
                }
                gpu::barrier::compute_to_host(cmd);
            });
        }
        evaluate_->run();
        fixed = device_sums();
    }
    VisibilityBins out;
    out.intensity_bins = params_.intensity_bins;
    out.gradient_bins = params_.gradient_bins;
    out.vis.resize(bins);
    out.e.resize(bins);
    for (std::size_t b = 0; b < bins; ++b) {
        out.e[b] = static_cast<double>(fixed[b]) / kFixedOne;
        out.vis[b] = corrected[b] * out.e[b];  // vis(b) = alpha(b) e(b): one opacity per bin
    }
    return out;
}

}  // namespace vistf
