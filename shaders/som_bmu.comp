#version 450
// SOM best-matching units: per sample, the nearest and second-nearest neuron by squared
// Euclidean distance, ties to the lowest index (the order (distance, index)). Exact, with
// pruning: the map is cut into BLOCK x BLOCK patches of neurons, and those into GROUP x GROUP
// groups of patches, each patch and group with its centroid and radius (host, per map). The
// patch of the sample's previous BMU (or, without one, of the nearest centroid) is searched
// first; then every group, and within it every patch, unless the triangle inequality
// |x - w| >= |x - c| - r puts all its neurons beyond the second-best distance found so far
// (with a safety margin for rounding). The feature count is a specialization constant so the
// per-neuron loop unrolls. The host orders the samples by their previous BMU so that
// neighbouring lanes search the same patches.
// Reference: compute/cluster/som.cpp (som_bmu_reference), the same distance per neuron.
layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;
layout(constant_id = 3) const uint DIMS = 8u;
layout(constant_id = 4) const uint BLOCK = 8u;
layout(constant_id = 5) const uint GROUP = 4u;

layout(std430, binding = 0) readonly buffer Samples { float samples[]; };  // count x DIMS
layout(std430, binding = 1) readonly buffer Weights { float weights[]; };  // neurons x DIMS, grid order
layout(std430, binding = 2) readonly buffer Patches { float patches[]; };  // per patch: centroid (DIMS), radius
layout(std430, binding = 3) writeonly buffer Result { uvec4 result[]; };   // first, second, d2 bits, patches searched
layout(std430, binding = 4) readonly buffer Groups { float groups[]; };    // per group of patches: centroid (DIMS), radius
layout(std430, binding = 5) readonly buffer Hints { uint hints[]; };       // per sample: its previous BMU, or ~0u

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

float group_distance(uint g) {
    float d = 0.0;
    for (uint k = 0u; k < DIMS; ++k) {
        const float e = x[k] - groups[g * (DIMS + 1u) + k];
        d += e * e;
    }
    return sqrt(d);
}

bool beyond(float distance, float radius) {
    const float lower = max(distance - radius, 0.0);
    return lower * lower > next * 1.0001 + 1e-30;
}

void main() {
    const uint s = gl_GlobalInvocationID.x;
    if (s >= pc.count) return;
    for (uint k = 0u; k < DIMS; ++k) x[k] = samples[s * DIMS + k];
    const uint side = pc.patches_per_side, n = side * side;
    // A first bound: the patch nearest by centroid within the group nearest by centroid, and
    // the patch of the previous BMU.
    const uint groups_per_side = (side + GROUP - 1u) / GROUP;
    uint near_group = 0u;
    float near_d = 1.0 / 0.0;
    for (uint g = 0u; g < groups_per_side * groups_per_side; ++g) {
        const float d = group_distance(g);
        if (d < near_d) {
            near_d = d;
            near_group = g;
        }
    }
    uint start = 0u;
    near_d = 1.0 / 0.0;
    const uint gr = (near_group / groups_per_side) * GROUP, gc = (near_group % groups_per_side) * GROUP;
    for (uint r = gr; r < min(gr + GROUP, side); ++r)
        for (uint c = gc; c < min(gc + GROUP, side); ++c) {
            const float d = centroid_distance(r * side + c);
            if (d < near_d) {
                near_d = d;
                start = r * side + c;
            }
        }
    search_patch(start);
    uint searched = 1u;
    uint hinted = start;
    if (hints[s] != ~0u) hinted = ((hints[s] / pc.m) / BLOCK) * side + (hints[s] % pc.m) / BLOCK;
    if (hinted != start) {
        search_patch(hinted);
        ++searched;
    }
    for (uint g = 0u; g < groups_per_side * groups_per_side; ++g) {
        if (beyond(group_distance(g), groups[g * (DIMS + 1u) + DIMS])) continue;
        const uint r0 = (g / groups_per_side) * GROUP, c0 = (g % groups_per_side) * GROUP;
        for (uint r = r0; r < min(r0 + GROUP, side); ++r)
            for (uint c = c0; c < min(c0 + GROUP, side); ++c) {
                const uint p = r * side + c;
                if (p == start || p == hinted || beyond(centroid_distance(p), patches[p * (DIMS + 1u) + DIMS])) continue;
                search_patch(p);
                ++searched;
            }
    }
    result[s] = uvec4(first, second, floatBitsToUint(best), searched);
}
