#pragma once
// Histogram of a volume's texel levels, on the GPU (shaders/volume_histogram.comp) and as
// the plain C++ reference it is tested against. Both bin level q into q * bins / (max+1).
#include <cstdint>
#include <span>
#include <vector>

#include "engine/gpu/volume_texture.hpp"

namespace vistf {

struct VolumeHistogramParams {
    std::uint32_t bins = 256;  ///< 1 ... 4096
};

/// Reference: `levels` are the texels from encode_texels (u8 or u16 per `e`).
std::vector<std::uint32_t> volume_histogram_reference(std::span<const std::byte> levels, const TextureEncoding& e,
                                                      const VolumeHistogramParams& params);

/// GPU: one dispatch over the resident volume, counts read back.
std::vector<std::uint32_t> volume_histogram_gpu(const gpu::Context& ctx, const gpu::VolumeTexture& volume,
                                                const VolumeHistogramParams& params);

}  // namespace vistf
