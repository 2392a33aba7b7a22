// The samples of one visibility ray, shared by visibility.comp (which marches and
// accumulates) and visibility_runs.comp (which records each ray's bin sequence once, so that
// visibility_replay.comp can re-accumulate it for new opacities without sampling again).
// The includer declares `p` (the view's RenderParams) and includes raycast_common.glsl;
// its `gradient_tex` is the R8_UINT gradient-magnitude image (the renderer's RGBA texels' w).
// Reference: compute/visibility/visibility.cpp (visibility_reference).

struct VisRay {
    vec3 o_v, d_v;  // voxel-space origin and direction
    float t_start, t_far, step;
};

// False when the pixel's ray misses the volume.
bool visibility_ray(uvec2 px, uint view, out VisRay r) {
    vec3 origin, dir;
    float t_near;
    const vec3 half_extent = 0.5 * p.extent.xyz;
    camera_ray(p, px, origin, dir);
    clip_to_box(origin, dir, half_extent, t_near, r.t_far);
    r.step = p.up.w;
    const float jitter = (p.image.w & FLAG_JITTER) != 0u ? hash01(px.x + p.image.x * px.y, p.image.z + view) : 0.0;
    precise float t_start = t_near + jitter * r.step;
    precise vec3 o_v = (origin + half_extent) * p.inv_spacing.xyz - 0.5;
    r.t_start = t_start;
    r.o_v = o_v;
    r.d_v = dir * p.inv_spacing.xyz;
    return t_near < r.t_far;
}

// Distance of sample k, and whether it lies past the exit.
float sample_t(VisRay r, uint k) { precise float t = r.t_start + float(k) * r.step; return t; }
bool past_exit(VisRay r, float t) { return t > r.t_far - EXIT_MARGIN * r.step; }

// |g| / gradient_max interpolated from the R8 magnitude texels: the same arithmetic as
// trilinear_gradient(v).w on the RGBA texels (interpolation is component-wise).
float trilinear_gradient_magnitude(vec3 v) {
    precise float g = trilinear_red(gradient_tex, v) * (1.0 / 255.0);
    return g;
}

// The TF bin (intensity fastest) of the sample at distance t.
uint sample_bin(VisRay r, float t) {
    precise vec3 v = r.o_v + r.d_v * t;
    precise float mapped = trilinear_level(v) * p.intensity_map.x + p.intensity_map.y;
    const float intensity = clamp(mapped, 0.0, 1.0);
    const uint bi = min(uint(intensity * float(p.tf_dims.x)), p.tf_dims.x - 1u);
    uint bg = 0u;
    if (p.tf_dims.y > 1u) bg = min(uint(trilinear_gradient_magnitude(v) * float(p.tf_dims.y)), p.tf_dims.y - 1u);
    return bi + p.tf_dims.x * bg;
}
