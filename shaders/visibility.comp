#version 450
// Observed visibility per TF bin (Wang, Chapter 3): rays from several viewpoints with the
// renderer's sampling (visibility_ray.glsl); each sample z falls in one bin b of the
// intensity x gradient-magnitude grid, and adds
//     e(b) += (1 - alpha_in)                 (eq. 3.14's e_i)
// where alpha_in is the opacity accumulated in front of z. Every sample of bin b has the
// bin's opacity alpha(b) (step-corrected on the host), so its visibility (eq. 3.2) sums to
//     vis(b) = sum (1 - alpha_in) * alpha(b) = alpha(b) * e(b),
// which the host forms; only e is accumulated here. No empty-space skipping: transparent
// samples count in e.
// Reference: compute/visibility/visibility.cpp (visibility_reference). For repeated
// evaluations, visibility_runs.comp + visibility_replay.comp give the same sums faster.
//
// Sums are 64-bit fixed point (2^-24 units) built from two 32-bit atomics with carry:
// integer addition is associative, so the result is the same bit for bit in any order.
#extension GL_GOOGLE_include_directive : require
#include "render_params.glsl"
#include "hash.glsl"
#include "fixed_point.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;

layout(std430, binding = 0) readonly buffer Views { RenderParams views[]; };  // one per z of the dispatch
layout(binding = 1) uniform usampler3D volume_tex;
layout(binding = 2) uniform usampler3D gradient_tex;
layout(std430, binding = 3) readonly buffer Opacity { float opacity[]; };  // per bin, step-corrected
layout(std430, binding = 4) buffer Sums { uvec2 sums[]; };              // per bin: e lo, hi

layout(binding = 5) uniform usampler3D no_data_tex;  // R8_UINT, 1 = no data (NO_DATA)
layout(binding = 6) uniform usampler3D label_tex;    // R16_UINT label ids (LABEL_BINS)
RenderParams p;  // the current view; raycast_common.glsl reads it
#include "raycast_common.glsl"
#include "visibility_ray.glsl"

#include "sums_flush.glsl"

void add_fixed(uint bin, float value) { flush_sums(bin, uvec2(to_fixed(value), 0u)); }

void main() {
    p = views[gl_GlobalInvocationID.z];
    const uvec2 px = gl_GlobalInvocationID.xy;
    if (px.x >= p.image.x || px.y >= p.image.y) return;
    VisRay r;
    if (!visibility_ray(px, gl_GlobalInvocationID.z, r)) return;
    float acc = 0.0;
    for (uint k = 0u;; ++k) {
        const float t = sample_t(r, k);
        if (past_exit(r, t)) break;
        const uint bin = sample_bin(r, t);
        const float transparency = 1.0 - acc;
        const float alpha = opacity[bin];
        precise float contribution = transparency * alpha;
        add_fixed(bin, transparency);
        acc += contribution;
        if (acc >= p.termination_opacity) break;  // only when the caller asks for early termination
    }
}
