#version 450
// Voxel features of the two-level clustering: intensity, gradient magnitude, second derivative
// along the gradient and the neighbourhood's first-order statistics (mean, standard deviation,
// entropy, skewness, kurtosis), one invocation per listed voxel of a z-slab.
// Reference: compute/cluster/voxel_features.cpp (features_at), operation for operation.
#extension GL_GOOGLE_include_directive : require
layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;

layout(std430, binding = 0) readonly buffer Values { float values[]; };    // slices z0.. of the volume
layout(std430, binding = 1) readonly buffer Voxels { uint voxels[]; };     // indices relative to slice z0
layout(std430, binding = 2) writeonly buffer Out { float features[]; };    // count x columns

layout(push_constant) uniform Push {
    uvec4 dims;     // nx, ny, nz, z0
    uvec4 run;      // count, first, columns, radius
    vec4 spacing;   // hx, hy, hz, value_min
    vec4 entropy;   // scale, bins, local statistics (0/1)
    uvec4 order0, order1;
} pc;

float at(int x, int y, int z) { return values[uint(x) + pc.dims.x * (uint(y) + pc.dims.y * (uint(z) - pc.dims.w))]; }

// The neighbourhood's histogram for the entropy, filled as window_statistics walks it.
uint hist[64];
int hist_bin(float s) {
    precise const float scaled = (s - pc.spacing.w) * pc.entropy.x;
    return max(min(int(pc.entropy.y) - 1, int(scaled)), 0);
}
#define WINDOW_SAMPLE(s) hist[hist_bin(s)] += 1u
#include "neighbourhood.glsl"

void main() {
    const uint r = gl_GlobalInvocationID.x + pc.run.y;
    if (r >= pc.run.x) return;
    const uint i = voxels[r] + pc.dims.w * pc.dims.x * pc.dims.y;
    const ivec3 n = ivec3(pc.dims.xyz);
    const ivec3 p = ivec3(i % pc.dims.x, (i / pc.dims.x) % pc.dims.y, i / (pc.dims.x * pc.dims.y));
    const int x = p.x, y = p.y, z = p.z;
    precise float f[8];  // the ratios written below, too, must not be fused or rewritten
    for (int k = 0; k < 8; ++k) f[k] = 0.0;
    f[0] = at(x, y, z);
    const CentralDifferences cd = central_differences(p, n, pc.spacing.xyz);
    const int xm = cd.lo.x, xp = cd.hi.x, ym = cd.lo.y, yp = cd.hi.y, zm = cd.lo.z, zp = cd.hi.z;
    const float dx = cd.dist.x, dy = cd.dist.y, dz = cd.dist.z, gx = cd.g.x, gy = cd.g.y, gz = cd.g.z, g2 = cd.g2;
    f[1] = sqrt(g2);
    precise float hxx = 0.0, hyy = 0.0, hzz = 0.0;
    if (n.x >= 3) { const int c = clamp(x, 1, n.x - 2); hxx = (at(c + 1, y, z) - 2.0 * at(c, y, z) + at(c - 1, y, z)) / (pc.spacing.x * pc.spacing.x); }
    if (n.y >= 3) { const int c = clamp(y, 1, n.y - 2); hyy = (at(x, c + 1, z) - 2.0 * at(x, c, z) + at(x, c - 1, z)) / (pc.spacing.y * pc.spacing.y); }
    if (n.z >= 3) { const int c = clamp(z, 1, n.z - 2); hzz = (at(x, y, c + 1) - 2.0 * at(x, y, c) + at(x, y, c - 1)) / (pc.spacing.z * pc.spacing.z); }
    precise const float hxy = dx > 0.0 && dy > 0.0 ? (at(xp, yp, z) - at(xp, ym, z) - at(xm, yp, z) + at(xm, ym, z)) / (dx * dy) : 0.0;
    precise const float hxz = dx > 0.0 && dz > 0.0 ? (at(xp, y, zp) - at(xp, y, zm) - at(xm, y, zp) + at(xm, y, zm)) / (dx * dz) : 0.0;
    precise const float hyz = dy > 0.0 && dz > 0.0 ? (at(x, yp, zp) - at(x, yp, zm) - at(x, ym, zp) + at(x, ym, zm)) / (dy * dz) : 0.0;
    if (g2 > 0.0) {
        precise const float q = gx * (hxx * gx + hxy * gy + hxz * gz) + gy * (hxy * gx + hyy * gy + hyz * gz) + gz * (hxz * gx + hyz * gy + hzz * gz);
        f[2] = q / g2;
    }
    if (pc.entropy.z > 0.0) {
        const int bins = int(pc.entropy.y);
        for (int b = 0; b < bins; ++b) hist[b] = 0u;
        // One pass: the moments and, through WINDOW_SAMPLE, the histogram.
        const WindowStatistics w = window_statistics(p, ivec3(pc.run.w), n, f[0], true);
        f[3] = w.mean;
        f[4] = w.sd;
        precise float plogp = 0.0;
        for (int b = 0; b < bins; ++b)
            if (hist[b] > 0u) {
                const float cb = float(hist[b]);
                plogp += cb * log2(cb);
            }
        f[5] = log2(w.count) - plogp / w.count;
        if (w.sd > 0.0) {
            f[6] = w.m3 / (w.var * w.sd);
            f[7] = w.m4 / (w.var * w.var);
        }
    }
    const uint columns = pc.run.z;
    for (uint c = 0u; c < columns; ++c) features[r * columns + c] = f[c < 4u ? pc.order0[c] : pc.order1[c - 4u]];
}
