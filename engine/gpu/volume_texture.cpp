#include "engine/gpu/volume_texture.hpp"

namespace vistf::gpu {

vk::Format texture_format(const TextureEncoding& e) {
    return e.texel == TextureEncoding::Texel::unorm8 ? vk::Format::eR8Unorm : vk::Format::eR16Unorm;
}

VolumeTexture upload_volume(const Context& ctx, const Volume& v) {
    const ValueRange range = value_range(v);
    const TextureEncoding enc = choose_texture_encoding(v, range);
    Image3D image(ctx, {static_cast<std::uint32_t>(v.dims[0]), static_cast<std::uint32_t>(v.dims[1]), static_cast<std::uint32_t>(v.dims[2])},
                  texture_format(enc));
    image.upload(encode_texels(v, enc));
    return VolumeTexture{std::move(image), enc, range};
}

}  // namespace vistf::gpu
