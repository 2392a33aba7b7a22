#version 450
// Each visibility ray's sequence of TF bins, run-length encoded, recorded once so that
// visibility_replay.comp can accumulate e(b) for new opacities without sampling the volume
// again: the samples do not depend on the opacities, only the compositing does.
//
// One pass with the sampling of visibility.comp. A ray's runs (bin << 16 | length, runs
// longer than 65535 samples split) go into 16-word blocks taken from a pool by an atomic
// counter: 15 runs, then the index of the ray's next block (NONE at the end); a 0 word ends
// a partly filled block. heads[ray] is the ray's first block. Block order depends on
// scheduling; the sums replayed from them do not. When the pool runs out, `overflow` is set
// and writing stops, but every ray still adds its run count to view_runs[view], so that the
// host can split the views into groups that fit and record each group again.
// With ACCUMULATE = 1 (the first pass) it also composites each sample with the opacity
// table, as visibility.comp does, and adds e(b) per run: the first evaluation comes free.
// The host dispatches views [view_base, view_base + z count); rays are numbered within the
// dispatch: (z * height + y) * width + x.
#extension GL_GOOGLE_include_directive : require
#include "render_params.glsl"
#include "hash.glsl"
#include "fixed_point.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
layout(constant_id = 2) const uint ACCUMULATE = 0u;

layout(std430, binding = 0) readonly buffer Views { RenderParams views[]; };
layout(binding = 1) uniform usampler3D volume_tex;
layout(binding = 2) uniform usampler3D gradient_tex;
layout(std430, binding = 3) writeonly buffer Heads { uint heads[]; };
layout(std430, binding = 4) buffer Blocks { uint blocks[]; };
layout(std430, binding = 5) buffer Pool {
    uint next_block;
    uint capacity;   // blocks in `blocks`
    uint overflow;
    uint pad;
    uint view_runs[];  // per view (all views, not only this dispatch's)
};
layout(std430, binding = 6) readonly buffer Opacity { float opacity[]; };  // per bin, step-corrected
layout(std430, binding = 7) buffer Sums { uvec2 sums[]; };                // per bin: e lo, hi
layout(push_constant) uniform Push { uint view_base; };

const uint NONE = 0xffffffffu;
const uint RUNS_PER_BLOCK = 15u;  // + 1 link word: 16-word blocks

layout(binding = 8) uniform usampler3D no_data_tex;  // R8_UINT, 1 = no data (NO_DATA)
layout(binding = 9) uniform usampler3D label_tex;    // R16_UINT label ids (LABEL_BINS)
RenderParams p;
#include "raycast_common.glsl"
#include "visibility_ray.glsl"

uint block = NONE, slot = RUNS_PER_BLOCK, count = 0u;
bool writing = true;

void emit(uint ray, uint run) {
    ++count;
    if (!writing) return;
    if (slot == RUNS_PER_BLOCK) {  // this block is full (or there is none yet): take one
        const uint b = atomicAdd(next_block, 1u);
        if (b >= capacity) {
            overflow = 1u;
            writing = false;
            return;
        }
        blocks[b * 16u + RUNS_PER_BLOCK] = NONE;
        if (block == NONE) heads[ray] = b;
        else blocks[block * 16u + RUNS_PER_BLOCK] = b;
        block = b;
        slot = 0u;
    }
    blocks[block * 16u + slot++] = run;
}

#include "sums_flush.glsl"

void flush(uint bin, uvec2 s) {
    if (ACCUMULATE != 0u) flush_sums(bin, s);
}

void main() {
    const uint view = view_base + gl_GlobalInvocationID.z;
    p = views[view];
    const uvec2 px = gl_GlobalInvocationID.xy;
    if (px.x >= p.image.x || px.y >= p.image.y) return;
    const uint ray = (gl_GlobalInvocationID.z * p.image.y + px.y) * p.image.x + px.x;
    heads[ray] = NONE;
    VisRay r;
    if (!visibility_ray(px, view, r)) return;
    uint bin = NONE, length = 0u;
    float acc = 0.0;
    bool live = true;           // compositing until early termination (recording goes on)
    uvec2 e = uvec2(0u);        // this run's e
    for (uint k = 0u;; ++k) {
        const float t = sample_t(r, k);
        if (past_exit(r, t)) break;
        const uint b = sample_bin(r, t);
        if (b != bin || length == 65535u) {
            if (length > 0u) {
                emit(ray, (bin << 16) | length);
                flush(bin, e);
            }
            bin = b;
            length = 0u;
            e = uvec2(0u);
        }
        ++length;
        if (ACCUMULATE == 1u && live) {  // exactly visibility.comp's per-sample arithmetic
            const float transparency = 1.0 - acc;
            precise float contribution = transparency * opacity[b];
            add64(e, to_fixed(transparency));
            acc += contribution;
            live = acc < p.termination_opacity;
        }
    }
    if (length > 0u) {
        emit(ray, (bin << 16) | length);
        flush(bin, e);
    }
    if (writing && block != NONE && slot < RUNS_PER_BLOCK) blocks[block * 16u + slot] = 0u;  // end of the ray's runs
    atomicAdd(view_runs[view], count);
}
