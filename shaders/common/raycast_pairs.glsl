// Trilinear samples from x-paired texels (VolumeImageLayout::x_pairs): texel i of a row
// holds the voxels clamp(i - 1) and clamp(i) of that row, so the two x neighbours of a cell
// come in one fetch and a sample takes 4 fetches instead of 8. The values and the
// arithmetic are those of trilinear_level / trilinear_gradient (raycast_common.glsl), so the
// C++ reference still matches exactly. Levels: RG8/RG16_UINT; gradient: RGBA16_UINT with
// each channel lo | hi << 8. The includer declares `p`, `volume_tex` and `gradient_tex`.

// The cell of sample v: interpolation weights, the paired texel column of x = c.x (clamped
// like clamp_voxel), and the clamped rows y, y + 1 and slices z, z + 1.
struct PairCell {
    vec3 w;
    int i;
    ivec2 y, z;
};

PairCell pair_cell(vec3 v) {
    const vec3 f = floor(v);
    precise vec3 w = v - f;
    const ivec3 c = ivec3(f);
    PairCell k;
    k.w = w;
    k.i = clamp(c.x, -1, int(p.dims.x) - 1) + 1;
    k.y = clamp(ivec2(c.y, c.y + 1), ivec2(0), ivec2(int(p.dims.y) - 1));
    k.z = clamp(ivec2(c.z, c.z + 1), ivec2(0), ivec2(int(p.dims.z) - 1));
    return k;
}

float trilinear_level_pairs(vec3 v) {
    const PairCell k = pair_cell(v);
    const vec3 w = k.w;
    const vec2 a00 = vec2(texelFetch(volume_tex, ivec3(k.i, k.y.x, k.z.x), 0).rg), a10 = vec2(texelFetch(volume_tex, ivec3(k.i, k.y.y, k.z.x), 0).rg);
    const vec2 a01 = vec2(texelFetch(volume_tex, ivec3(k.i, k.y.x, k.z.y), 0).rg), a11 = vec2(texelFetch(volume_tex, ivec3(k.i, k.y.y, k.z.y), 0).rg);
    const float x00 = lerp1(a00.x, a00.y, w.x), x10 = lerp1(a10.x, a10.y, w.x), x01 = lerp1(a01.x, a01.y, w.x), x11 = lerp1(a11.x, a11.y, w.x);
    return lerp1(lerp1(x00, x10, w.y), lerp1(x01, x11, w.y), w.z);
}

vec4 trilinear_gradient_pairs(vec3 v) {
    const PairCell k = pair_cell(v);
    const vec3 w = k.w;
    const uvec4 t00 = texelFetch(gradient_tex, ivec3(k.i, k.y.x, k.z.x), 0), t10 = texelFetch(gradient_tex, ivec3(k.i, k.y.y, k.z.x), 0);
    const uvec4 t01 = texelFetch(gradient_tex, ivec3(k.i, k.y.x, k.z.y), 0), t11 = texelFetch(gradient_tex, ivec3(k.i, k.y.y, k.z.y), 0);
    const vec4 x00 = lerp4(vec4(t00 & 0xffu), vec4(t00 >> 8u), w.x), x10 = lerp4(vec4(t10 & 0xffu), vec4(t10 >> 8u), w.x);
    const vec4 x01 = lerp4(vec4(t01 & 0xffu), vec4(t01 >> 8u), w.x), x11 = lerp4(vec4(t11 & 0xffu), vec4(t11 >> 8u), w.x);
    precise vec4 g = lerp4(lerp4(x00, x10, w.y), lerp4(x01, x11, w.y), w.z) * (1.0 / 255.0);
    return g;
}
