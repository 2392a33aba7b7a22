#pragma once
// A volume resident on the device: its 3-D image plus the encoding that maps texels back
// to data values (see engine/volume/texture_encoding.hpp).
#include "engine/gpu/image3d.hpp"
#include "engine/volume/texture_encoding.hpp"

namespace vistf::gpu {

struct VolumeTexture {
    Image3D image;
    TextureEncoding encoding;
    ValueRange range;
};

vk::Format texture_format(const TextureEncoding& e);

/// Uploads `v` as an R8/R16 UNORM 3-D image. Throws DeviceError (with the volume's size and
/// the device's limit) when the device cannot hold it.
VolumeTexture upload_volume(const Context& ctx, const Volume& v);

}  // namespace vistf::gpu
