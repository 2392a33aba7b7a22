#pragma once
// The GPU ray caster (shaders/raycast.comp): the volume, its gradients and hooks live on the
// device once; a TF (table + occupancy grid) can be swapped cheaply; each render() is one
// dispatch into a float RGBA buffer read back to the host.
#include <map>
#include <memory>

#include "engine/gpu/buffer.hpp"
#include "engine/gpu/compute_pipeline.hpp"
#include "engine/gpu/image3d.hpp"
#include "engine/render/device_volume.hpp"
#include "engine/render/camera.hpp"
#include "engine/render/render_inputs.hpp"

namespace vistf {

class GpuRenderer {
public:
    /// `x_pairs`: allow x-paired volume images (half the texel fetches, twice the memory);
    /// they are used only when they fit comfortably.
    /// Reads `volume`'s images (uploaded there once); `volume` must outlive this renderer.
    explicit GpuRenderer(const DeviceVolume& volume, bool x_pairs = true);
    /// The same with `hooks` (uploaded here) in place of those `volume`'s data carries.
    GpuRenderer(const DeviceVolume& volume, const RenderHooks& hooks, bool x_pairs = true);
    /// Uploads `vol` for itself.
    GpuRenderer(const gpu::Context& ctx, const VolumeRenderData& vol, bool x_pairs = true);
    bool x_paired() const { return pair_flag_ != 0; }
    /// Pipelines compiled so far (one per flag combination used; never again for a new TF
    /// size or image size, whose descriptor sets come from an arena).
    int pipelines_built() const { return pipelines_built_; }
    void set_transfer_function(const TfRenderData& tf);
    /// Renders one image; `params` from make_render_params with this volume and TF.
    RgbaImage render(const RenderParams& params);
    /// Renders several images in one submission (one dispatch each).
    std::vector<RgbaImage> render_batch(const std::vector<RenderParams>& params);

private:
    void ensure_targets(std::size_t count, std::uint32_t width, std::uint32_t height);
    /// The pipeline for one combination of feature flags (built on first use).
    gpu::ComputePipeline& pipeline_for(std::uint32_t flags);
    vk::DescriptorSet set_for(std::size_t target, std::uint32_t flags);
    void drop_sets();

    const gpu::Context& ctx_;
    std::array<std::uint32_t, 3> dims_;
    GpuRenderer(std::unique_ptr<DeviceVolume> owned, bool x_pairs);
    std::unique_ptr<DeviceVolume> owned_;  // only with the uploading constructor
    const gpu::Image3D* volume_ = nullptr;
    const gpu::Image3D* gradient_ = nullptr;
    const gpu::Image3D* no_data_ = nullptr;  // R8 mask or a 1-voxel placeholder
    std::unique_ptr<gpu::Image3D> labels_, multiplier_, occupancy_;
    std::uint32_t pair_flag_ = 0;  ///< flag_x_pairs when the volume images are x-paired
    std::unique_ptr<gpu::Buffer> tf_, label_table_;
    vk::raii::Sampler sampler_{nullptr};
    std::map<std::uint32_t, std::unique_ptr<gpu::ComputePipeline>> pipelines_;
    int pipelines_built_ = 0;
    gpu::DescriptorArena sets_;
    struct Target {
        std::unique_ptr<gpu::Buffer> params, pixels;
        std::map<std::uint32_t, vk::DescriptorSet> sets;  ///< per pipeline
    };
    std::vector<Target> targets_;
    std::uint32_t target_w_ = 0, target_h_ = 0;
};

/// One view of `vol` under `tf` as the front ends show it: the TF prepared for settings.step,
/// rendered on the GPU, and exposed (exposure.hpp) over settings.background.
RgbaImage render_view(const gpu::Context& ctx, const VolumeRenderData& vol, const TransferFunction& tf, const RenderSettings& settings,
                      const CameraSpec& camera);

}  // namespace vistf
