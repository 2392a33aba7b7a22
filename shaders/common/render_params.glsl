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

struct RenderParams {
    vec4 eye;            // xyz: eye (mm); w: 1 for orthographic
    vec4 forward;        // xyz; w: tan(fov/2) or orthographic half height (mm)
    vec4 right;          // xyz; w: image aspect (width / height)
    vec4 up;             // xyz; w: step length (mm)
    vec4 extent;         // xyz: volume extent (mm); w: opacity-correction exponent (step / reference length)
    vec4 spacing;        // xyz: voxel size (mm); w: early ray termination opacity
    uvec4 dims;          // xyz: voxels; w: block size (voxels) of the occupancy grid
    uvec4 image;         // x: width, y: height, z: seed, w: flags (also the FLAGS specialization constant)
    uvec4 tf_dims;       // x: intensity bins, y: gradient bins, z: labels in the table
    uvec4 blocks;        // xyz: occupancy grid size
    vec4 intensity_map;  // x, y: normalised intensity = x * level + y (raw level); z: shading gradient threshold; w: shininess
    vec4 lighting;       // x: ambient, y: diffuse, z: specular
    vec4 background;     // rgba, composited behind the volume
    vec4 inv_spacing;    // xyz: 1 / spacing, computed on the host (GPU division may not be correctly rounded)
    vec4 inv_dir;        // xyz: 1 / forward for orthographic views (host-computed, as above)
};

// Samples must lie this fraction of a step inside the exit: on axis-aligned rays the last
// sample often falls exactly on the exit face, where one rounding would decide.
const float EXIT_MARGIN = 1e-4;

#endif
