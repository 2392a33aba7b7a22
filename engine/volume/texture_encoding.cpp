#include "engine/volume/texture_encoding.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace vistf {

TextureEncoding choose_texture_encoding(const Volume& v, ValueRange range) {
    TextureEncoding e;
    if (v.type == ScalarType::u8) {
        e.texel = TextureEncoding::Texel::u8;
        e.max_level = 255;
        return e;
    }
    e.offset = range.min;
    const double span = range.max - range.min;
    if (!is_float(v.type) && span <= 65535) {
        e.step = 1;  // integer data, one level per value: lossless
        return e;
    }
    e.step = span > 0 ? span / 65535.0 : 1.0;
    e.lossless = span == 0;
    return e;
}

std::vector<std::byte> encode_texels(const Volume& v, const TextureEncoding& e) {
    std::vector<std::byte> out(v.voxel_count() * e.texel_bytes());
    visit_voxels(v, [&](const auto* p, std::size_t n) {
        const double inv = 1.0 / e.step;
        const double top = e.max_level;
        if (e.texel == TextureEncoding::Texel::u8) {
            auto* o = reinterpret_cast<std::uint8_t*>(out.data());
            for (std::size_t i = 0; i < n; ++i)
                o[i] = static_cast<std::uint8_t>(std::clamp(std::round((static_cast<double>(p[i]) - e.offset) * inv), 0.0, top));
        } else {
            auto* o = reinterpret_cast<std::uint16_t*>(out.data());
            for (std::size_t i = 0; i < n; ++i)
                o[i] = static_cast<std::uint16_t>(std::clamp(std::round((static_cast<double>(p[i]) - e.offset) * inv), 0.0, top));
        }
    });
    return out;
}

}  // namespace vistf
