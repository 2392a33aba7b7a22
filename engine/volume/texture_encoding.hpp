#pragma once
// How a volume's values become integer levels on the device: 8- or 16-bit unsigned texels
// (R8/R16_UINT, interpolated by the shaders themselves), with an affine map back to data:
//     value = offset + level * step,   level in 0 ... max_level.
// u8 volumes are stored as they are; integer volumes whose range spans at most 65536
// values are stored losslessly; anything else is quantised to 65536 levels over its range.
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "engine/volume/volume.hpp"

namespace vistf {

struct TextureEncoding {
    enum class Texel { u8, u16 } texel = Texel::u16;
    std::uint32_t max_level = 65535;  ///< 255 or 65535
    double offset = 0;                ///< data value of level 0
    double step = 1;                  ///< data value per level
    bool lossless = true;

    std::size_t texel_bytes() const { return texel == Texel::u8 ? 1 : 2; }
    /// The format of the levels image (gpu_volume.hpp: the plain and magnitude-only layouts).
    std::string_view texel_name() const { return texel == Texel::u8 ? "R8_UINT" : "R16_UINT"; }
    double value_of_level(double level) const { return offset + level * step; }
};

TextureEncoding choose_texture_encoding(const Volume& v, ValueRange range);

/// The integer level of every voxel (uint8 or uint16 values as bytes, native order).
std::vector<std::byte> encode_texels(const Volume& v, const TextureEncoding& e);

/// Level i of encode_texels' output.
inline std::uint32_t level_at(std::span<const std::byte> levels, TextureEncoding::Texel texel, std::size_t i) {
    if (texel == TextureEncoding::Texel::u8) return std::to_integer<std::uint32_t>(levels[i]);
    return std::to_integer<std::uint32_t>(levels[2 * i]) | std::to_integer<std::uint32_t>(levels[2 * i + 1]) << 8;  // little-endian hosts
}

}  // namespace vistf
