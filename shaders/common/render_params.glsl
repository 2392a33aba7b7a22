// Parameters of one ray-casting pass, shared with C++ (engine/render/render_params.hpp,
// which static_asserts the same size). std140, vec4-sized members only.
#ifndef VISTF_RENDER_PARAMS_GLSL
#define VISTF_RENDER_PARAMS_GLSL

const uint FLAG_JITTER = 1u;            // jittered ray starts
const uint FLAG_SHADING = 2u;           // Blinn-Phong from the gradient
const uint FLAG_GRADIENT = 4u;          // fetch the gradient (2-D TF or shading)
const uint FLAG_SKIPPING = 8u;          // empty-space skipping through the occupancy grid
const uint FLAG_LABELS_REPLACE = 16u;   // colour/opacity from the per-label table
const uint FLAG_LABELS_MODULATE = 32u;  // TF colour/opacity times the per-label table
const uint FLAG_MULTIPLIER = 64u;       // opacity times the per-voxel multiplier
const uint FLAG_X_PAIRS = 128u;         // the volume images are x-paired (raycast_pairs.glsl)
const uint FLAG_NO_DATA = 256u;         // samples whose nearest voxel has no data are skipped (no_data_tex)
const uint FLAG_LABELS_SMOOTH = 512u;   // a sample's label by the 8 neighbours' membership (smooth_label), not the nearest voxel's

// Every scalar has a name; it packs after a vec3 (std140 and std430 agree here). The
// offsets are fixed: engine/render/render_params.hpp asserts them, and a unit test compares
// them with glslang's reflection of this struct (build/shaders/render_params.reflect.txt).
struct RenderParams {
    vec3 eye;                   // 0: eye (mm)
    float orthographic;         // 12: 1 for an orthographic camera, else 0
    vec3 forward;               // 16
    float half_height;          // 28: tan(fov/2), or the orthographic half height (mm)
    vec3 right;                 // 32
    float aspect;               // 44: image width / height
    vec3 up;                    // 48
    float step;                 // 60: sample distance (mm)
    vec3 extent;                // 64: volume extent (mm)
    float opacity_exponent;     // 76: step / reference length (the TF table is corrected by it)
    vec3 spacing;               // 80: voxel size (mm)
    float termination_opacity;  // 92: early ray termination
    uvec3 dims;                 // 96: voxels
    uint block_size;            // 108: voxels per occupancy block edge
    uvec2 image;                // 112: width, height
    uint seed;                  // 120: jitter seed (visibility: of view 0)
    uint flags;                 // 124: FLAG_* (also the FLAGS specialization constant)
    uint intensity_bins;        // 128: TF bins
    uint gradient_bins;         // 132
    uint label_count;           // 136: entries in the label table
    uint pad0;
    uvec3 blocks;               // 144: occupancy grid size
    uint pad1;
    float level_scale;          // 160: normalised intensity = level_scale * raw level + level_offset
    float level_offset;         // 164
    float shade_threshold;      // 168: no shading below this normalised |g|
    float shininess;            // 172
    float ambient;              // 176
    float diffuse;              // 180
    float specular;             // 184
    float pad2;
    vec4 background;            // 192: rgba, composited behind the volume
    vec3 inv_spacing;           // 208: 1 / spacing, on the host (GPU division may not be correctly rounded)
    float pad3;
    vec3 inv_dir;               // 224: 1 / forward for orthographic views (host-computed, as above)
    float pad4;
};

// Samples must lie this fraction of a step inside the exit: on axis-aligned rays the last
// sample often falls exactly on the exit face, where one rounding would decide.
const float EXIT_MARGIN = 1e-4;

#endif
