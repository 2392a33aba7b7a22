#pragma once
// A volume resident on the device, shared by every kernel that reads it: the renderer, the
// visibility pass and the IGM histograms. Each image layout (gpu_volume.hpp) is uploaded once,
// on first use, and kept: auto-tf uploads the magnitude-only images for its histograms and
// visibility and the renderer's images for --render, instead of once per kernel.
#include <array>
#include <memory>

#include "engine/gpu/context.hpp"
#include "engine/render/gpu_volume.hpp"
#include "engine/render/render_inputs.hpp"

namespace vistf {

class DeviceVolume {
public:
    /// `vol` must outlive this object (its host data is what the layouts are made from).
    DeviceVolume(const gpu::Context& ctx, const VolumeRenderData& vol);
    DeviceVolume(const DeviceVolume&) = delete;
    DeviceVolume& operator=(const DeviceVolume&) = delete;

    const gpu::Context& context() const { return ctx_; }
    const VolumeRenderData& data() const { return vol_; }

    /// The images in `layout`, uploading them on first use. Throws DeviceError when the device
    /// cannot hold them.
    const GpuVolumeImages& images(VolumeImageLayout layout) const;
    /// Whether the x-paired layout fits comfortably: at most half the device memory budget, its
    /// largest image within maxMemoryAllocationSize, and within maxImageDimension3D.
    bool x_pairs_fit() const;
    /// Uploads so far (for tests and reports: one per layout used).
    int uploads() const { return uploads_; }

private:
    const gpu::Context& ctx_;
    const VolumeRenderData& vol_;
    mutable std::array<std::unique_ptr<GpuVolumeImages>, 3> layouts_;  // by VolumeImageLayout
    mutable int uploads_ = 0;
};

}  // namespace vistf
