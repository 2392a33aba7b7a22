// The samples of one visibility ray, shared by visibility.comp (which marches and
// accumulates) and visibility_runs.comp (which records each ray's bin sequence once, so that
// visibility_replay.comp can re-accumulate it for new opacities without sampling again).
// The includer declares `p` (the view's RenderParams) and includes raycast_common.glsl;
// its `gradient_tex` is the R8_UINT gradient-magnitude image (the renderer's RGBA texels' w),
// and `no_data_tex` the R8_UINT no-data mask, read when the NO_DATA specialization constant
// is 1: a sample whose nearest voxel has no data falls in the extra bin after the TF's
// (opacity 0), which the host drops. With the LABEL_BINS specialization constant 1, a sample's
// bin is instead the label id of its nearest voxel (`label_tex`, R16_UINT), with 2 its
// smooth_label: the visibility per cluster of a label-hook overview, by the rule its
// rendering colours each sample with.
// Reference: compute/visibility/visibility.cpp (visibility_reference).

#define VisRay VoxelRay

layout(constant_id = 3) const uint NO_DATA = 0u;
layout(constant_id = 4) const uint LABEL_BINS = 0u;

// False when the pixel's ray misses the volume. Each view jitters with its own seed.
bool visibility_ray(uvec2 px, uint view, out VisRay r) { return voxel_ray(px, p.seed + view, r); }

// |g| / gradient_max interpolated from the R8 magnitude texels: the same arithmetic as
// trilinear_gradient(v).w on the RGBA texels (interpolation is component-wise).
float trilinear_gradient_magnitude(vec3 v) {
    precise float g = trilinear_red(gradient_tex, v) * (1.0 / 255.0);
    return g;
}

// The TF bin (intensity fastest) of the sample at distance t.
uint sample_bin(VisRay r, float t) {
    precise vec3 v = r.o_v + r.d_v * t;
    if (NO_DATA != 0u && texelFetch(no_data_tex, clamp_voxel(ivec3(floor(v + 0.5))), 0).r != 0u) return p.intensity_bins * p.gradient_bins;
    if (LABEL_BINS != 0u) {
        const uint id = LABEL_BINS == 2u ? smooth_label(label_tex, v) : texelFetch(label_tex, clamp_voxel(ivec3(floor(v + 0.5))), 0).r;
        return min(id, p.intensity_bins * p.gradient_bins - 1u);
    }
    precise float mapped = trilinear_level(v) * p.level_scale + p.level_offset;
    const float intensity = clamp(mapped, 0.0, 1.0);
    const uint bi = min(uint(intensity * float(p.intensity_bins)), p.intensity_bins - 1u);
    uint bg = 0u;
    if (p.gradient_bins > 1u) bg = min(uint(trilinear_gradient_magnitude(v) * float(p.gradient_bins)), p.gradient_bins - 1u);
    return bi + p.intensity_bins * bg;
}
