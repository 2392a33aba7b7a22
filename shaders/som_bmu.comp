#version 450
// SOM best-matching units: per sample, the nearest and second-nearest neuron by squared
// Euclidean distance, ties to the lowest index (the order (distance, index)). Exact, with
// pruning: the map is cut into BLOCK x BLOCK patches of neurons, each with its centroid and
// radius (host, per map); the patch of the nearest centroid is searched first, then every
// other patch unless the triangle inequality |x - w| >= |x - c| - r puts all its neurons
// beyond the second-best distance found (with a safety margin for rounding). The feature
// count is a specialization constant so the per-neuron loop unrolls. The host orders the
// samples by their previous BMU so that neighbouring lanes search the same patches.
// Reference: compute/cluster/som.cpp (som_bmu_reference), the same distance per neuron.
layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;
layout(constant_id = 3) const uint DIMS = 8u;
layout(constant_id = 4) const uint BLOCK = 8u;

layout(std430, binding = 0) readonly buffer Samples { float samples[]; };  // count x DIMS
layout(std430, binding = 1) readonly buffer Weights { float weights[]; };  // neurons x DIMS, grid order
layout(std430, binding = 2) readonly buffer Patches { float patches[]; };  // per patch: centroid (DIMS), radius
layout(std430, binding = 3) writeonly buffer Result { uvec4 result[]; };   // first, second, d2 bits, 0

layout(push_constant) uniform Push {
    uint count, m, patches_per_side;
} pc;

float x[DIMS];
float best = 1.0 / 0.0, next = 1.0 / 0.0;
uint first = 0u, second = 0u;

void offer(float d, uint i) {
    if (d < best || (d == best && i < first)) {
        next = best;
        second = first;
        best = d;
        first = i;
    } else if (d < next || (d == next && i < second)) {
        next = d;
        second = i;
    }
}

void search_patch(uint p) {
    const uint r0 = (p / pc.patches_per_side) * BLOCK, c0 = (p % pc.patches_per_side) * BLOCK;
    const uint r1 = min(r0 + BLOCK, pc.m), c1 = min(c0 + BLOCK, pc.m);
    for (uint r = r0; r < r1; ++r)
        for (uint c = c0; c < c1; ++c) {
            const uint i = r * pc.m + c;
            precise float d = 0.0;
            for (uint k = 0u; k < DIMS; ++k) {
                precise const float e = x[k] - weights[i * DIMS + k];
                d += e * e;
            }
            offer(d, i);
        }
}

float centroid_distance(uint p) {
    float d = 0.0;
    for (uint k = 0u; k < DIMS; ++k) {
        const float e = x[k] - patches[p * (DIMS + 1u) + k];
        d += e * e;
    }
    return sqrt(d);
}

void main() {
    const uint s = gl_GlobalInvocationID.x;
    if (s >= pc.count) return;
    for (uint k = 0u; k < DIMS; ++k) x[k] = samples[s * DIMS + k];
    const uint n = pc.patches_per_side * pc.patches_per_side;
    uint nearest = 0u;
    float nearest_d = 1.0 / 0.0;
    for (uint p = 0u; p < n; ++p) {
        const float d = centroid_distance(p);
        if (d < nearest_d) {
            nearest_d = d;
            nearest = p;
        }
    }
    search_patch(nearest);
    for (uint p = 0u; p < n; ++p) {
        if (p == nearest) continue;
        const float radius = patches[p * (DIMS + 1u) + DIMS];
        const float lower = max(centroid_distance(p) - radius, 0.0);
        if (lower * lower > next * 1.0001 + 1e-30) continue;
        search_patch(p);
    }
    result[s] = uvec4(first, second, floatBitsToUint(best), 0u);
}
