#version 450
// Histogram of a volume's texel levels: bins[b] = number of voxels whose integer level q
// (q = round(texel * max_level)) falls in bin b = q * BINS / (max_level + 1).
// Reference: compute/histogram/volume_histogram.cpp (volume_histogram_reference).
//
// Each workgroup accumulates into shared memory, then adds its counts to the global
// buffer with integer atomics: the result is exact and independent of scheduling.

layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;
layout(constant_id = 3) const uint BINS = 256;

layout(binding = 0) uniform sampler3D volume;
layout(std430, binding = 1) buffer Counts { uint counts[]; };

layout(push_constant) uniform Push {
    uvec3 dims;
    uint max_level;  // 255 for R8_UNORM, 65535 for R16_UNORM
} pc;

shared uint local_counts[BINS];

void main() {
    const uint lane = gl_LocalInvocationIndex;
    const uint lanes = gl_WorkGroupSize.x * gl_WorkGroupSize.y * gl_WorkGroupSize.z;
    for (uint b = lane; b < BINS; b += lanes) local_counts[b] = 0;
    barrier();

    const uvec3 p = gl_GlobalInvocationID;
    if (all(lessThan(p, pc.dims))) {
        const float texel = texelFetch(volume, ivec3(p), 0).r;
        const uint q = uint(texel * float(pc.max_level) + 0.5);
        const uint bin = min(q * BINS / (pc.max_level + 1), BINS - 1);
        atomicAdd(local_counts[bin], 1);
    }
    barrier();

    for (uint b = lane; b < BINS; b += lanes)
        if (local_counts[b] != 0) atomicAdd(counts[b], local_counts[b]);
}
