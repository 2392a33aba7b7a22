#include "engine/gpu/volume_texture.hpp"

#include <algorithm>

#include "engine/io/payload.hpp"
#include "engine/util/errors.hpp"

namespace vistf::gpu {

vk::Format texture_format(const TextureEncoding& e) {
    return e.texel == TextureEncoding::Texel::unorm8 ? vk::Format::eR8Unorm : vk::Format::eR16Unorm;
}

VolumeTexture upload_volume(const Context& ctx, const Volume& v) {
    const ValueRange range = value_range(v);
    const TextureEncoding enc = choose_texture_encoding(v, range);
    // Say how large the volume is and what the device holds before trying to allocate.
    const double bytes = static_cast<double>(v.voxel_count() * enc.texel_bytes());
    const vk::DeviceSize heap = ctx.largest_device_heap();
    if (bytes > static_cast<double>(heap))
        throw DeviceError(ctx.device_name() + ": the volume needs " + io::format_bytes(bytes) + " as a " + std::string(enc.texel_name()) +
                          " 3-D image, more than the device's largest memory heap (" + io::format_bytes(static_cast<double>(heap)) + ")");
    Image3D image(ctx, {static_cast<std::uint32_t>(v.dims[0]), static_cast<std::uint32_t>(v.dims[1]), static_cast<std::uint32_t>(v.dims[2])},
                  texture_format(enc));
    image.upload(encode_texels(v, enc));
    return VolumeTexture{std::move(image), enc, range};
}

}  // namespace vistf::gpu
