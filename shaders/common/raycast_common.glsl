// Sampling shared by raycast.comp and visibility.comp, so both see the same samples.
// The includer declares `p` (RenderParams with dims) and the integer textures `volume_tex`
// (R8/R16_UINT levels) and `gradient_tex` (RGBA8_UINT). Interpolation runs on the raw
// integers, which float represents exactly; callers scale by host-computed constants, so no
// driver-specific UNORM conversion enters the result.
//
// `precise` and the written-out lerp keep the compiler from fusing multiply-adds, so the
// arithmetic is exactly that of the C++ reference (engine/render/reference_sampling.hpp):
// samples on axis-aligned rays often fall exactly on bin edges, where one rounding decides.

float lerp1(float a, float b, float t) { precise float r = a * (1.0 - t) + b * t; return r; }
vec4 lerp4(vec4 a, vec4 b, float t) { precise vec4 r = a * (1.0 - t) + b * t; return r; }
#ifndef VISTF_RAYCAST_COMMON_GLSL
#define VISTF_RAYCAST_COMMON_GLSL

ivec3 clamp_voxel(ivec3 c) { return clamp(c, ivec3(0), ivec3(p.dims.xyz) - 1); }

// Trilinear interpolation of the raw integers in the red channel of `tex`.
float trilinear_red(usampler3D tex, vec3 v) {
    const vec3 f = floor(v);
    precise vec3 w = v - f;
    const ivec3 c = ivec3(f);
    const float c000 = float(texelFetch(tex, clamp_voxel(c), 0).r);
    const float c100 = float(texelFetch(tex, clamp_voxel(c + ivec3(1, 0, 0)), 0).r);
    const float c010 = float(texelFetch(tex, clamp_voxel(c + ivec3(0, 1, 0)), 0).r);
    const float c110 = float(texelFetch(tex, clamp_voxel(c + ivec3(1, 1, 0)), 0).r);
    const float c001 = float(texelFetch(tex, clamp_voxel(c + ivec3(0, 0, 1)), 0).r);
    const float c101 = float(texelFetch(tex, clamp_voxel(c + ivec3(1, 0, 1)), 0).r);
    const float c011 = float(texelFetch(tex, clamp_voxel(c + ivec3(0, 1, 1)), 0).r);
    const float c111 = float(texelFetch(tex, clamp_voxel(c + ivec3(1, 1, 1)), 0).r);
    const float x00 = lerp1(c000, c100, w.x), x10 = lerp1(c010, c110, w.x), x01 = lerp1(c001, c101, w.x), x11 = lerp1(c011, c111, w.x);
    return lerp1(lerp1(x00, x10, w.y), lerp1(x01, x11, w.y), w.z);
}

// Interpolated raw level (0 ... max level).
float trilinear_level(vec3 v) { return trilinear_red(volume_tex, v); }

// The label of the sample at v with smooth boundaries (issue 35): of the ids of its 8
// neighbouring voxels, the one whose voxels carry the largest summed trilinear weight, ties to
// the smaller id. A boundary then runs where two labels' memberships cross, smooth within a
// cell, instead of along the nearest voxel's cube faces; a cell of one label keeps it exactly.
// Reference: reference::Sampler::smooth_label (engine/render/reference_sampling.hpp).
uint smooth_label(usampler3D tex, vec3 v) {
    const vec3 f = floor(v);
    precise vec3 w = v - f;
    const ivec3 c = ivec3(f);
    uint ids[8];
    float weight[8];
    for (int k = 0; k < 8; ++k) {
        const ivec3 o = ivec3(k & 1, (k >> 1) & 1, k >> 2);
        ids[k] = texelFetch(tex, clamp_voxel(c + o), 0).r;
        precise float wx = o.x == 1 ? w.x : 1.0 - w.x;
        precise float wy = o.y == 1 ? w.y : 1.0 - w.y;
        precise float wz = o.z == 1 ? w.z : 1.0 - w.z;
        precise float wxy = wx * wy;
        precise float wxyz = wxy * wz;
        weight[k] = wxyz;
    }
    uint best = ids[0];
    float best_membership = -1.0;
    for (int a = 0; a < 8; ++a) {
        precise float m = 0.0;
        for (int b = 0; b < 8; ++b)
            if (ids[b] == ids[a]) m += weight[b];
        if (m > best_membership || (m == best_membership && ids[a] < best)) {
            best_membership = m;
            best = ids[a];
        }
    }
    return best;
}

// Interpolated gradient texel in [0, 1]: xyz = normal * 0.5 + 0.5, w = |g| / gmax.
vec4 trilinear_gradient(vec3 v) {
    const vec3 f = floor(v);
    precise vec3 w = v - f;
    const ivec3 c = ivec3(f);
    const vec4 c000 = vec4(texelFetch(gradient_tex, clamp_voxel(c), 0));
    const vec4 c100 = vec4(texelFetch(gradient_tex, clamp_voxel(c + ivec3(1, 0, 0)), 0));
    const vec4 c010 = vec4(texelFetch(gradient_tex, clamp_voxel(c + ivec3(0, 1, 0)), 0));
    const vec4 c110 = vec4(texelFetch(gradient_tex, clamp_voxel(c + ivec3(1, 1, 0)), 0));
    const vec4 c001 = vec4(texelFetch(gradient_tex, clamp_voxel(c + ivec3(0, 0, 1)), 0));
    const vec4 c101 = vec4(texelFetch(gradient_tex, clamp_voxel(c + ivec3(1, 0, 1)), 0));
    const vec4 c011 = vec4(texelFetch(gradient_tex, clamp_voxel(c + ivec3(0, 1, 1)), 0));
    const vec4 c111 = vec4(texelFetch(gradient_tex, clamp_voxel(c + ivec3(1, 1, 1)), 0));
    const vec4 x00 = lerp4(c000, c100, w.x), x10 = lerp4(c010, c110, w.x), x01 = lerp4(c001, c101, w.x), x11 = lerp4(c011, c111, w.x);
    precise vec4 g = lerp4(lerp4(x00, x10, w.y), lerp4(x01, x11, w.y), w.z) * (1.0 / 255.0);
    return g;
}

// Exit distance of the ray (voxel space) from the box [lo, hi].
float box_exit(vec3 o, vec3 inv_d, vec3 lo, vec3 hi) {
    const vec3 t0 = (lo - o) * inv_d, t1 = (hi - o) * inv_d;
    const vec3 tmax = max(t0, t1);
    return min(min(tmax.x, tmax.y), tmax.z);
}

vec3 safe_inverse(vec3 d) {
    return vec3(abs(d.x) > 1e-12 ? 1.0 / d.x : 1e12, abs(d.y) > 1e-12 ? 1.0 / d.y : 1e12, abs(d.z) > 1e-12 ? 1.0 / d.z : 1e12);
}

// The ray of pixel px (centre of the pixel), row 0 at the top.
void camera_ray(RenderParams q, uvec2 px, out vec3 origin, out vec3 dir) {
    precise float sx = (2.0 * (float(px.x) + 0.5) / float(q.image.x) - 1.0) * q.aspect;
    precise float sy = 1.0 - 2.0 * (float(px.y) + 0.5) / float(q.image.y);
    precise vec3 offset = q.right.xyz * sx + q.up.xyz * sy;
    if (q.orthographic > 0.5) {
        precise vec3 o = q.eye.xyz + offset * q.half_height;
        origin = o;
        dir = q.forward.xyz;
    } else {
        origin = q.eye.xyz;
        precise vec3 d = q.forward.xyz + offset * q.half_height;
        dir = d * (1.0 / sqrt(dot(d, d)));
    }
}

// Entry and exit distances of the ray through the volume's box [-half, half].
// Orthographic views use the host's reciprocal of the (constant) direction.
void clip_to_box(vec3 origin, vec3 dir, vec3 half_extent, out float t_near, out float t_far) {
    const vec3 inv_dir = p.orthographic > 0.5 ? p.inv_dir.xyz : safe_inverse(dir);
    precise vec3 t0 = (-half_extent - origin) * inv_dir, t1 = (half_extent - origin) * inv_dir;
    const vec3 tmin = min(t0, t1), tmax = max(t0, t1);
    t_near = max(max(tmin.x, tmin.y), max(tmin.z, 0.0));
    t_far = min(min(tmax.x, tmax.y), tmax.z);
}


// A pixel's ray in voxel space (voxel centres at integer coordinates), set up the same way
// for rendering and visibility; the C++ twin is voxel_ray in engine/render/reference_sampling.hpp.
// `precise` everywhere the references compute without fused multiply-adds.
struct VoxelRay {
    vec3 o_v, d_v;  // voxel-space origin and direction
    vec3 dir;       // world-space direction (the headlight's)
    float t_start, t_far, step;
};

// False when the pixel's ray misses the volume; `seed` picks the jitter.
bool voxel_ray(uvec2 px, uint seed, out VoxelRay r) {
    vec3 origin, dir;
    float t_near;
    const vec3 half_extent = 0.5 * p.extent.xyz;
    camera_ray(p, px, origin, dir);
    clip_to_box(origin, dir, half_extent, t_near, r.t_far);
    r.dir = dir;
    r.step = p.step;
    const float jitter = (p.flags & FLAG_JITTER) != 0u ? hash01(px.x + p.image.x * px.y, seed) : 0.0;
    precise float t_start = t_near + jitter * r.step;
    precise vec3 o_v = (origin + half_extent) * p.inv_spacing.xyz - 0.5;
    r.t_start = t_start;
    r.o_v = o_v;
    r.d_v = dir * p.inv_spacing.xyz;
    return t_near < r.t_far;
}

// Distance of sample k, and whether it lies past the exit.
float sample_t(VoxelRay r, uint k) { precise float t = r.t_start + float(k) * r.step; return t; }
bool past_exit(VoxelRay r, float t) { return t > r.t_far - EXIT_MARGIN * r.step; }

#endif
