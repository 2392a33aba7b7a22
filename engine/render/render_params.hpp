#pragma once
// C++ mirror of shaders/common/render_params.glsl (std140; vec4-sized members only).
#include <cstdint>

namespace vistf {

enum RenderFlags : std::uint32_t {
    flag_jitter = 1,
    flag_shading = 2,
    flag_gradient = 4,
    flag_skipping = 8,
    flag_labels_replace = 16,
    flag_labels_modulate = 32,
    flag_multiplier = 64,
    flag_x_pairs = 128,  ///< set by GpuRenderer when its volume images are x-paired
};

struct RenderParams {
    float eye[4];
    float forward[4];
    float right[4];
    float up[4];
    float extent[4];
    float spacing[4];
    std::uint32_t dims[4];
    std::uint32_t image[4];
    std::uint32_t tf_dims[4];
    std::uint32_t blocks[4];
    float intensity_map[4];
    float lighting[4];
    float background[4];
    float inv_spacing[4];
    float inv_dir[4];
};
static_assert(sizeof(RenderParams) == 15 * 16, "must match shaders/common/render_params.glsl");

/// As EXIT_MARGIN in render_params.glsl.
inline constexpr float kExitMargin = 1e-4f;

}  // namespace vistf
