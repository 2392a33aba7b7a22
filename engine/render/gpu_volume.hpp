#pragma once
// The renderer's inputs on the device as integer textures: levels (R8/R16_UINT) and the
// gradient volume (RGBA8_UINT). Shared by the ray caster, the visibility pass and the IGM
// histogram, which all interpolate or read raw texels (see raycast_common.glsl).
#include <memory>

#include "engine/gpu/image3d.hpp"
#include "engine/render/render_inputs.hpp"

namespace vistf {

struct GpuVolumeImages {
    std::unique_ptr<gpu::Image3D> levels, gradient;
};

/// Uploads `vol`; throws DeviceError (with sizes and the limit) when the device cannot hold it.
/// `magnitude_only`: the gradient image is R8_UINT with only |g| / gradient_max (the RGBA
/// texels' w channel), all that the visibility kernels read: a quarter of the texel data.
GpuVolumeImages upload_volume_images(const gpu::Context& ctx, const VolumeRenderData& vol, bool magnitude_only = false);

}  // namespace vistf
