#version 450
// Each visibility ray's sequence of TF bins, run-length encoded, recorded once so that
// visibility_replay.comp can accumulate visibility for new opacities without sampling the
// volume again: the samples do not depend on the opacities, only the compositing does.
// Two passes with the same sampling as visibility.comp: WRITE = 0 counts each ray's runs
// (the host turns the counts into offsets), WRITE = 1 writes them as (bin << 16 | length),
// runs longer than 65535 samples split. The host dispatches views [view_base, view_base + z
// count); ray ids are local to the dispatch: (z * height + y) * width + x. Runs of all views
// may exceed one buffer, so the write pass runs once per chunk of views.
#extension GL_GOOGLE_include_directive : require
#include "render_params.glsl"
#include "hash.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(constant_id = 2) const uint WRITE = 0u;

layout(std430, binding = 0) readonly buffer Views { RenderParams views[]; };
layout(binding = 1) uniform usampler3D volume_tex;
layout(binding = 2) uniform usampler3D gradient_tex;
layout(std430, binding = 3) buffer RayRuns { uint ray_runs[]; };  // WRITE = 0: counts out; 1: offsets in
layout(std430, binding = 4) writeonly buffer Runs { uint runs[]; };
layout(push_constant) uniform Push { uint view_base; };

RenderParams p;
#include "raycast_common.glsl"
#include "visibility_ray.glsl"

void main() {
    const uint view = view_base + gl_GlobalInvocationID.z;
    p = views[view];
    const uvec2 px = gl_GlobalInvocationID.xy;
    if (px.x >= p.image.x || px.y >= p.image.y) return;
    const uint ray = (gl_GlobalInvocationID.z * p.image.y + px.y) * p.image.x + px.x;
    VisRay r;
    uint count = 0u;
    if (visibility_ray(px, view, r)) {
        uint at = WRITE == 1u ? ray_runs[ray] : 0u;
        uint bin = 0xffffffffu, length = 0u;
        for (uint k = 0u;; ++k) {
            const float t = sample_t(r, k);
            if (past_exit(r, t)) break;
            const uint b = sample_bin(r, t);
            if (b == bin && length < 65535u) {
                ++length;
                continue;
            }
            if (length > 0u) {
                if (WRITE == 1u) runs[at++] = (bin << 16) | length;
                ++count;
            }
            bin = b;
            length = 1u;
        }
        if (length > 0u) {
            if (WRITE == 1u) runs[at] = (bin << 16) | length;
            ++count;
        }
    }
    if (WRITE == 0u) ray_runs[ray] = count;
}
