#version 450
// Voxel assignment of the two-level clustering (eq. 4.10): each voxel's feature row goes to
// the cluster i minimising |f - c_i| / weight_i, compared as |f - c_i|^2 / weight_i^2; ties
// to the lowest index. Centres and weights fit in shared memory (k <= 256).
// Reference: compute/cluster/cluster_assign.cpp (assign_reference), same operations.
layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;
layout(constant_id = 3) const uint DIMS = 8u;

layout(std430, binding = 0) readonly buffer Features { float features[]; };  // rows x DIMS
layout(std430, binding = 1) readonly buffer Centres { float centres[]; };    // k x DIMS, then k weights^2
layout(std430, binding = 2) writeonly buffer Labels { uint labels[]; };

layout(push_constant) uniform Push {
    uint rows, k, first;
} pc;

shared float c[256 * DIMS];
shared float w2[256];

void main() {
    for (uint j = gl_LocalInvocationID.x; j < pc.k * DIMS; j += gl_WorkGroupSize.x) c[j] = centres[j];
    for (uint j = gl_LocalInvocationID.x; j < pc.k; j += gl_WorkGroupSize.x) w2[j] = centres[pc.k * DIMS + j];
    barrier();
    const uint r = gl_GlobalInvocationID.x + pc.first;
    if (r >= pc.rows) return;
    float f[DIMS];
    for (uint d = 0u; d < DIMS; ++d) f[d] = features[r * DIMS + d];
    float best = 1.0 / 0.0;
    uint label = 0u;
    for (uint i = 0u; i < pc.k; ++i) {
        precise float d2 = 0.0;
        for (uint d = 0u; d < DIMS; ++d) {
            precise const float e = f[d] - c[i * DIMS + d];
            d2 += e * e;
        }
        precise const float score = d2 / w2[i];
        if (score < best) {
            best = score;
            label = i;
        }
    }
    labels[r] = label;
}
