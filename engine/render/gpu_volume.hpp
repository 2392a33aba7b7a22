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
    /// R8_UINT, 1 per voxel without data, in every layout (read at the nearest voxel); a
    /// 1-voxel placeholder when the volume has none (FLAG_NO_DATA is off then).
    std::unique_ptr<gpu::Image3D> no_data;
};

enum class VolumeImageLayout {
    plain,           ///< levels R8/R16_UINT, gradient RGBA8_UINT, one texel per voxel
    magnitude_only,  ///< gradient R8_UINT with only |g| / gradient_max (the RGBA texels' w):
                     ///< all the visibility kernels read, a quarter of the gradient data
    x_pairs,         ///< texel i of a row holds voxels clamp(i - 1) and clamp(i) of that row
                     ///< (width + 1 texels): levels RG8/RG16_UINT, gradient RGBA16_UINT with
                     ///< each channel lo | hi << 8. A trilinear sample takes 4 fetches, not 8
                     ///< (raycast_pairs.glsl); llvmpipe renders 15-22% faster with it.
};

/// Device memory of the images of a volume of `dims` voxels in `layout`, in bytes.
std::uint64_t volume_image_bytes(const std::array<std::size_t, 3>& dims, TextureEncoding::Texel texel, VolumeImageLayout layout);

/// Uploads `vol`; throws DeviceError (with sizes and the limit) when the device cannot hold it.
GpuVolumeImages upload_volume_images(const gpu::Context& ctx, const VolumeRenderData& vol, VolumeImageLayout layout = VolumeImageLayout::plain);

}  // namespace vistf
