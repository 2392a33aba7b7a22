#version 450
// Observed visibility per TF bin (Wang, Chapter 3): rays from several viewpoints with the
// renderer's sampling (raycast_common.glsl); each sample z falls in one bin b of the
// intensity x gradient-magnitude grid, and adds
//     vis(b) += (1 - alpha_in) * alpha(z)    (eq. 3.2)
//     e(b)   += (1 - alpha_in)               (eq. 3.14's e_i)
// where alpha_in is the opacity accumulated in front of z and alpha(z) its bin's opacity
// (step-corrected on the host). No empty-space skipping: transparent samples count in e.
// Reference: compute/visibility/visibility.cpp (visibility_reference).
//
// Sums are 64-bit fixed point (2^-24 units) built from two 32-bit atomics with carry:
// integer addition is associative, so the result is the same bit for bit in any order.
#extension GL_GOOGLE_include_directive : require
#include "render_params.glsl"
#include "hash.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;

layout(std430, binding = 0) readonly buffer Views { RenderParams views[]; };  // one per z of the dispatch
layout(binding = 1) uniform usampler3D volume_tex;
layout(binding = 2) uniform usampler3D gradient_tex;
layout(std430, binding = 3) readonly buffer Opacity { float opacity[]; };  // per bin, step-corrected
layout(std430, binding = 4) buffer Sums { uvec4 sums[]; };              // per bin: vis lo, hi; e lo, hi

RenderParams p;  // the current view; raycast_common.glsl reads it
#include "raycast_common.glsl"

const float FIXED_ONE = 16777216.0;  // 2^24

void add_fixed(uint bin, uint component, float value) {
    precise float scaled = value * FIXED_ONE + 0.5;
    const uint v = uint(scaled);
    if (v == 0u) return;
    const uint old = atomicAdd(sums[bin][component], v);
    if (old > 0xffffffffu - v) atomicAdd(sums[bin][component + 1u], 1u);  // carry into the high word
}

void main() {
    p = views[gl_GlobalInvocationID.z];
    const uvec2 px = gl_GlobalInvocationID.xy;
    if (px.x >= p.image.x || px.y >= p.image.y) return;
    vec3 origin, dir;
    float t_near, t_far;
    const vec3 half_extent = 0.5 * p.extent.xyz;
    camera_ray(p, px, origin, dir);
    clip_to_box(origin, dir, half_extent, t_near, t_far);
    if (!(t_near < t_far)) return;

    const float step = p.up.w;
    const float jitter = (p.image.w & FLAG_JITTER) != 0u ? hash01(px.x + p.image.x * px.y, p.image.z + gl_GlobalInvocationID.z) : 0.0;
    precise float t_start = t_near + jitter * step;
    precise vec3 o_v = (origin + half_extent) * p.inv_spacing.xyz - 0.5;
    const vec3 d_v = dir * p.inv_spacing.xyz;
    float acc = 0.0;
    for (uint k = 0u;; ++k) {
        precise float t = t_start + float(k) * step;
        if (t > t_far - EXIT_MARGIN * step) break;
        precise vec3 v = o_v + d_v * t;
        precise float mapped = trilinear_level(v) * p.intensity_map.x + p.intensity_map.y;
        const float intensity = clamp(mapped, 0.0, 1.0);
        const uint bi = min(uint(intensity * float(p.tf_dims.x)), p.tf_dims.x - 1u);
        uint bg = 0u;
        if (p.tf_dims.y > 1u) bg = min(uint(trilinear_gradient(v).w * float(p.tf_dims.y)), p.tf_dims.y - 1u);
        const uint bin = bi + p.tf_dims.x * bg;
        const float transparency = 1.0 - acc;
        const float alpha = opacity[bin];
        precise float contribution = transparency * alpha;
        add_fixed(bin, 0u, contribution);
        add_fixed(bin, 2u, transparency);
        acc += contribution;
        if (acc >= p.spacing.w) break;  // only when the caller asks for early termination
    }
}
