#pragma once
// C++ mirror of shaders/common/render_params.glsl (std140 in a uniform, std430 in the
// visibility views buffer: the same layout for these members).
#include <cstddef>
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
    flag_no_data = 256,  ///< the volume has voxels without data (VolumeRenderData::no_data)
    flag_labels_smooth = 512,  ///< labels by the 8 neighbours' membership (LabelHook::smooth)
};

// Field by field as the GLSL struct, at the offsets it states; tests compare these with
// glslang's reflection of the shader (test_render_params_layout.cpp).
struct RenderParams {
    float eye[3];
    float orthographic;  ///< 1 for an orthographic camera, else 0
    float forward[3];
    float half_height;   ///< tan(fov/2), or the orthographic half height (mm)
    float right[3];
    float aspect;        ///< image width / height
    float up[3];
    float step;          ///< sample distance (mm)
    float extent[3];     ///< volume extent (mm)
    float opacity_exponent;  ///< step / reference length (the TF table is corrected by it)
    float spacing[3];
    float termination_opacity;  ///< early ray termination
    std::uint32_t dims[3];
    std::uint32_t block_size;   ///< voxels per occupancy block edge
    std::uint32_t image[2];     ///< width, height
    std::uint32_t seed;         ///< jitter seed (visibility: of view 0)
    std::uint32_t flags;        ///< RenderFlags
    std::uint32_t intensity_bins;
    std::uint32_t gradient_bins;
    std::uint32_t label_count;  ///< entries in the label table
    std::uint32_t pad0;
    std::uint32_t blocks[3];    ///< occupancy grid size
    std::uint32_t pad1;
    float level_scale;  ///< normalised intensity = level_scale * raw level + level_offset
    float level_offset;
    float shade_threshold;  ///< no shading below this normalised |g|
    float shininess;
    float ambient;
    float diffuse;
    float specular;
    float pad2;
    float background[4];   ///< rgba, composited behind the volume
    float inv_spacing[3];  ///< 1 / spacing, on the host (GPU division may not be correctly rounded)
    float pad3;
    float inv_dir[3];      ///< 1 / forward for orthographic views (host-computed)
    float pad4;
};

/// Each field's name and byte offset, in declaration order (for the layout test).
struct RenderParamsField {
    const char* name;
    std::size_t offset;
};
#define VISTF_FIELD(f) RenderParamsField{#f, offsetof(RenderParams, f)}
inline constexpr RenderParamsField kRenderParamsFields[] = {
    VISTF_FIELD(eye), VISTF_FIELD(orthographic), VISTF_FIELD(forward), VISTF_FIELD(half_height), VISTF_FIELD(right),
    VISTF_FIELD(aspect), VISTF_FIELD(up), VISTF_FIELD(step), VISTF_FIELD(extent), VISTF_FIELD(opacity_exponent),
    VISTF_FIELD(spacing), VISTF_FIELD(termination_opacity), VISTF_FIELD(dims), VISTF_FIELD(block_size), VISTF_FIELD(image),
    VISTF_FIELD(seed), VISTF_FIELD(flags), VISTF_FIELD(intensity_bins), VISTF_FIELD(gradient_bins), VISTF_FIELD(label_count),
    VISTF_FIELD(blocks), VISTF_FIELD(level_scale), VISTF_FIELD(level_offset), VISTF_FIELD(shade_threshold), VISTF_FIELD(shininess),
    VISTF_FIELD(ambient), VISTF_FIELD(diffuse), VISTF_FIELD(specular), VISTF_FIELD(background), VISTF_FIELD(inv_spacing),
    VISTF_FIELD(inv_dir)};
#undef VISTF_FIELD
static_assert(sizeof(RenderParams) == 240, "must match shaders/common/render_params.glsl");
static_assert(offsetof(RenderParams, orthographic) == 12 && offsetof(RenderParams, image) == 112 && offsetof(RenderParams, flags) == 124 &&
                  offsetof(RenderParams, level_scale) == 160 && offsetof(RenderParams, inv_dir) == 224,
              "offsets as stated in shaders/common/render_params.glsl");

/// As EXIT_MARGIN in render_params.glsl.
inline constexpr float kExitMargin = 1e-4f;

}  // namespace vistf
