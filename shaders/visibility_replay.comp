#version 450
// e(b) per TF bin (and so vis(b) = alpha(b) e(b)) from the recorded bin runs of every ray
// (visibility_runs.comp, in linked 16-word blocks): the same per-sample compositing and 2^-24 fixed-point values as
// visibility.comp, summed per run in registers and added to the global sums once per run. Integer sums are
// associative, so the result equals visibility.comp's bit for bit, at a fraction of its
// cost: no texture fetches, and one atomic per run instead of per sample.
#extension GL_GOOGLE_include_directive : require
#include "render_params.glsl"
#include "fixed_point.glsl"

layout(local_size_x_id = 0) in;

layout(std430, binding = 0) readonly buffer Views { RenderParams views[]; };
layout(std430, binding = 1) readonly buffer Heads { uint heads[]; };    // first block of each ray
layout(std430, binding = 2) readonly buffer Blocks { uint blocks[]; };  // 15 runs + next block
layout(std430, binding = 3) readonly buffer Opacity { float opacity[]; };
layout(std430, binding = 4) buffer Sums { uvec2 sums[]; };  // per bin: e lo, hi

layout(push_constant) uniform Push {
    uint rays;           // of this chunk of views: views * width * height
    uint rays_per_view;  // width * height
    uint view_base;      // first view of the chunk
};

#include "sums_flush.glsl"

void flush(uint bin, uvec2 s) { flush_sums(bin, s); }

void main() {
    const uint ray = gl_GlobalInvocationID.x;
    if (ray >= rays) return;
    const float early_termination = views[view_base + ray / rays_per_view].termination_opacity;
    float acc = 0.0;
    uint block = heads[ray], slot = 0u;
    while (block != 0xffffffffu) {
        if (slot == 15u) {  // on to the ray's next block
            block = blocks[block * 16u + 15u];
            slot = 0u;
            continue;
        }
        const uint run = blocks[block * 16u + slot++];
        if (run == 0u) break;  // the end of a partly filled last block
        const uint bin = run >> 16, length = run & 0xffffu;
        const float alpha = opacity[bin];
        uvec2 e = uvec2(0u);
        bool done = false;
        for (uint k = 0u; k < length; ++k) {
            const float transparency = 1.0 - acc;
            precise float contribution = transparency * alpha;
            add64(e, to_fixed(transparency));
            acc += contribution;
            if (acc >= early_termination) {
                done = true;
                break;
            }
        }
        flush(bin, e);
        if (done) return;
    }
}
