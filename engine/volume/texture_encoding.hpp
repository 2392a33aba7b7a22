#pragma once
// How a volume is stored on the device: as 8- or 16-bit normalised texels of a 3-D image
// (sampled with hardware trilinear filtering), with an affine map back to data values:
//     value = offset + level * step,   level = texel * max_level (0 ... max_level).
// u8 volumes are stored as they are; integer volumes whose range spans at most 65536
// values are stored losslessly; anything else is quantised to 65536 levels over its range.
#include <cstdint>
#include <string_view>
#include <vector>

#include "engine/volume/volume.hpp"

namespace vistf {

struct TextureEncoding {
    enum class Texel { unorm8, unorm16 } texel = Texel::unorm16;
    std::uint32_t max_level = 65535;  ///< 255 or 65535
    double offset = 0;                ///< data value of level 0
    double step = 1;                  ///< data value per level
    bool lossless = true;

    std::size_t texel_bytes() const { return texel == Texel::unorm8 ? 1 : 2; }
    std::string_view texel_name() const { return texel == Texel::unorm8 ? "R8_UNORM" : "R16_UNORM"; }
    double value_of_level(double level) const { return offset + level * step; }
};

TextureEncoding choose_texture_encoding(const Volume& v, ValueRange range);

/// The integer level of every voxel (uint8 or uint16 values as bytes, native order).
std::vector<std::byte> encode_texels(const Volume& v, const TextureEncoding& e);

}  // namespace vistf
