#version 450
// The IGM histogram: voxel counts per (intensity, gradient-magnitude) bin, binned exactly as
// the renderer and the visibility pass bin a sample at a voxel centre: intensity =
// level * map.x + map.y over the volume's range, gradient bin from the gradient texel's
// magnitude byte. Integer atomics: exact and order-independent.
// Reference: compute/histogram/igm_histogram.cpp (igm_histogram_reference).
layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;

layout(binding = 0) uniform usampler3D volume_tex;    // R8/R16_UINT levels
layout(binding = 1) uniform usampler3D gradient_tex;  // R8_UINT, |g| / gmax x 255 (magnitude-only layout)
layout(std430, binding = 2) buffer Counts { uint counts[]; };

layout(push_constant) uniform Push {
    uvec4 dims;  // xyz voxels
    uvec4 bins;  // x intensity, y gradient
    vec4 map;    // x, y: normalised intensity = x * level + y
} pc;

void main() {
    const uvec3 p = gl_GlobalInvocationID;
    if (any(greaterThanEqual(p, pc.dims.xyz))) return;
    precise float mapped = float(texelFetch(volume_tex, ivec3(p), 0).r) * pc.map.x + pc.map.y;
    const float intensity = clamp(mapped, 0.0, 1.0);
    const uint bi = min(uint(intensity * float(pc.bins.x)), pc.bins.x - 1u);
    precise float g = float(texelFetch(gradient_tex, ivec3(p), 0).r) * (1.0 / 255.0);
    const uint bg = min(uint(g * float(pc.bins.y)), pc.bins.y - 1u);
    atomicAdd(counts[bi + pc.bins.x * bg], 1u);
}
