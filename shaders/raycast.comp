#version 450
// Direct volume rendering by ray casting, one invocation per pixel.
// Reference: engine/render/reference_renderer.cpp (the same steps, in the same order).
//
// Rays run in the volume's physical frame (mm, box centred at the origin), are clipped to
// the box, sampled every `step` mm from a (jittered) start, and composited front to back
// with opacity correction alpha' = 1 - (1 - alpha)^(step / reference length), which the
// host has applied to the TF table per bin (it is constant per bin). Samples are
// trilinear interpolations done here from texelFetch (of x-paired texels, raycast_pairs.glsl,
// when the volume fits twice), not by the sampler, so the CPU reference can reproduce them
// exactly. TF lookup is by bin (nearest).
#extension GL_GOOGLE_include_directive : require
#include "render_params.glsl"
#include "hash.glsl"

layout(local_size_x_id = 0, local_size_y_id = 1) in;
// The feature flags are a specialization constant, not a uniform: each combination is its
// own pipeline, and disabled features are compiled out. (llvmpipe runs invocations as SIMD
// lanes under masks, where even an untaken uniform branch costs time.)
layout(constant_id = 2) const uint FLAGS = 0u;

layout(std140, binding = 0) uniform Params { RenderParams p; };
layout(binding = 1) uniform usampler3D volume_tex;     // levels: R8/R16_UINT, or x-paired RG8/RG16_UINT (FLAG_X_PAIRS)
layout(binding = 2) uniform usampler3D gradient_tex;   // RGBA8_UINT (x-paired: RGBA16_UINT): normal * 0.5 + 0.5, |g| / gmax, x 255
layout(std430, binding = 3) readonly buffer Tf { vec4 tf[]; };
layout(binding = 4) uniform usampler3D label_tex;      // R16_UINT label ids
layout(std430, binding = 5) readonly buffer Labels { vec4 label_rgba[]; };
layout(binding = 6) uniform sampler3D multiplier_tex;  // R32_SFLOAT opacity multiplier
layout(binding = 7) uniform usampler3D occupancy_tex;  // R8_UINT per block, 0 = transparent
layout(std430, binding = 8) writeonly buffer Out { vec4 pixels[]; };
layout(binding = 9) uniform usampler3D no_data_tex;    // R8_UINT, 1 = no data (FLAG_NO_DATA)

#include "raycast_common.glsl"
#include "raycast_pairs.glsl"

void main() {
    const uvec2 px = gl_GlobalInvocationID.xy;
    if (px.x >= p.image.x || px.y >= p.image.y) return;
    const uint flags = FLAGS;

    VoxelRay ray;
    const bool hit = voxel_ray(px, p.seed, ray);
    const vec3 dir = ray.dir;

    vec4 acc = vec4(0.0);
    if (hit) {
        const float step = ray.step, t_start = ray.t_start, t_far = ray.t_far;
        const vec3 o_v = ray.o_v, d_v = ray.d_v;
        const vec3 inv_dv = safe_inverse(d_v);
        const int block = int(p.block_size);
        const ivec3 last_block = ivec3(p.blocks.xyz) - 1;
        uint k = 0u;
        ivec3 current_block = ivec3(-1);  // occupancy is looked up only when the block changes
        for (;;) {
            const float t = sample_t(ray, k);
            if (past_exit(ray, t)) break;
            precise vec3 v = o_v + d_v * t;
            if ((flags & FLAG_SKIPPING) != 0u) {
                const ivec3 b = clamp(ivec3(floor(v)) / block, ivec3(0), last_block);
                if (any(notEqual(b, current_block)) && texelFetch(occupancy_tex, b, 0).r == 0u) {
                    // Jump to the block's exit, staying on the sample lattice; step back one
                    // sample so that none beyond the exit is ever skipped.
                    const vec3 lo = mix(vec3(b * block), vec3(-1.0), equal(b, ivec3(0)));
                    const vec3 hi = mix(vec3((b + 1) * block), vec3(p.dims.xyz), equal(b, last_block));
                    const float t_exit = box_exit(o_v, inv_dv, lo, hi);
                    const float k_exit = ceil((t_exit - t_start) / step) - 1.0;
                    k = max(k + 1u, uint(max(k_exit, 0.0)));
                    continue;
                }
                current_block = b;
            }
            if ((flags & FLAG_NO_DATA) != 0u && texelFetch(no_data_tex, clamp_voxel(ivec3(floor(v + 0.5))), 0).r != 0u) {
                k += 1u;  // no data: transparent
                continue;
            }
            const bool pairs = (flags & FLAG_X_PAIRS) != 0u;
            precise float mapped = (pairs ? trilinear_level_pairs(v) : trilinear_level(v)) * p.level_scale + p.level_offset;
            const float intensity = clamp(mapped, 0.0, 1.0);
            const uint bi = min(uint(intensity * float(p.intensity_bins)), p.intensity_bins - 1u);
            vec4 g = vec4(0.0);
            uint bg = 0u;
            if ((flags & FLAG_GRADIENT) != 0u) {
                g = pairs ? trilinear_gradient_pairs(v) : trilinear_gradient(v);
                bg = min(uint(g.w * float(p.gradient_bins)), p.gradient_bins - 1u);
            }
            vec4 c = tf[bi + p.intensity_bins * bg];
            if ((flags & (FLAG_LABELS_REPLACE | FLAG_LABELS_MODULATE | FLAG_MULTIPLIER)) != 0u) {
                const ivec3 nearest = clamp_voxel(ivec3(floor(v + 0.5)));
                if ((flags & (FLAG_LABELS_REPLACE | FLAG_LABELS_MODULATE)) != 0u) {
                    const uint id = (flags & FLAG_LABELS_SMOOTH) != 0u ? smooth_label(label_tex, v) : texelFetch(label_tex, nearest, 0).r;
                    const vec4 lc = id < p.label_count ? label_rgba[id] : vec4(0.0);
                    c = (flags & FLAG_LABELS_REPLACE) != 0u ? lc : c * lc;
                }
                if ((flags & FLAG_MULTIPLIER) != 0u) c.a = clamp(c.a * texelFetch(multiplier_tex, nearest, 0).r, 0.0, 1.0);
            }
            if (c.a > 0.0) {
                const float alpha = c.a;  // corrected for the step on the host
                vec3 rgb = c.rgb;
                if ((flags & FLAG_SHADING) != 0u && g.w >= p.shade_threshold) {
                    vec3 n = g.xyz * 2.0 - 1.0;
                    const float len = length(n);
                    if (len > 1e-3) {
                        n /= len;
                        // Headlight: light and view along -dir, so the half vector is -dir too.
                        const float ndl = abs(dot(n, dir));
                        rgb = min(rgb * (p.ambient + p.diffuse * ndl) + p.specular * pow(ndl, p.shininess), vec3(1.0));
                    }
                }
                acc.rgb += (1.0 - acc.a) * alpha * rgb;
                acc.a += (1.0 - acc.a) * alpha;
                if (acc.a >= p.termination_opacity) break;
            }
            k += 1u;
        }
    }
    pixels[px.x + p.image.x * px.y] = vec4(acc.rgb + (1.0 - acc.a) * p.background.rgb, acc.a + (1.0 - acc.a) * p.background.a);
}
