#version 450
// Voxel features of the two-level clustering: intensity, gradient magnitude, second derivative
// along the gradient and the neighbourhood's first-order statistics (mean, standard deviation,
// entropy, skewness, kurtosis), one invocation per listed voxel of a z-slab.
// Reference: compute/cluster/voxel_features.cpp (features_at), operation for operation.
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

float at(uint x, uint y, uint z) { return values[x + pc.dims.x * (y + pc.dims.y * (z - pc.dims.w))]; }

void main() {
    const uint r = gl_GlobalInvocationID.x + pc.run.y;
    if (r >= pc.run.x) return;
    const uint i = voxels[r] + pc.dims.w * pc.dims.x * pc.dims.y;
    const uint nx = pc.dims.x, ny = pc.dims.y, nz = pc.dims.z;
    const uint x = i % nx, y = (i / nx) % ny, z = i / (nx * ny);
    float f[8];
    for (int k = 0; k < 8; ++k) f[k] = 0.0;
    f[0] = at(x, y, z);
    const uint xm = x > 0u ? x - 1u : x, xp = x + 1u < nx ? x + 1u : x;
    const uint ym = y > 0u ? y - 1u : y, yp = y + 1u < ny ? y + 1u : y;
    const uint zm = z > 0u ? z - 1u : z, zp = z + 1u < nz ? z + 1u : z;
    precise const float dx = float(xp - xm) * pc.spacing.x, dy = float(yp - ym) * pc.spacing.y, dz = float(zp - zm) * pc.spacing.z;
    precise const float gx = dx > 0.0 ? (at(xp, y, z) - at(xm, y, z)) / dx : 0.0;
    precise const float gy = dy > 0.0 ? (at(x, yp, z) - at(x, ym, z)) / dy : 0.0;
    precise const float gz = dz > 0.0 ? (at(x, y, zp) - at(x, y, zm)) / dz : 0.0;
    precise const float g2 = gx * gx + gy * gy + gz * gz;
    f[1] = sqrt(g2);
    precise float hxx = 0.0, hyy = 0.0, hzz = 0.0;
    if (nx >= 3u) { const uint c = clamp(x, 1u, nx - 2u); hxx = (at(c + 1u, y, z) - 2.0 * at(c, y, z) + at(c - 1u, y, z)) / (pc.spacing.x * pc.spacing.x); }
    if (ny >= 3u) { const uint c = clamp(y, 1u, ny - 2u); hyy = (at(x, c + 1u, z) - 2.0 * at(x, c, z) + at(x, c - 1u, z)) / (pc.spacing.y * pc.spacing.y); }
    if (nz >= 3u) { const uint c = clamp(z, 1u, nz - 2u); hzz = (at(x, y, c + 1u) - 2.0 * at(x, y, c) + at(x, y, c - 1u)) / (pc.spacing.z * pc.spacing.z); }
    precise const float hxy = dx > 0.0 && dy > 0.0 ? (at(xp, yp, z) - at(xp, ym, z) - at(xm, yp, z) + at(xm, ym, z)) / (dx * dy) : 0.0;
    precise const float hxz = dx > 0.0 && dz > 0.0 ? (at(xp, y, zp) - at(xp, y, zm) - at(xm, y, zp) + at(xm, y, zm)) / (dx * dz) : 0.0;
    precise const float hyz = dy > 0.0 && dz > 0.0 ? (at(x, yp, zp) - at(x, yp, zm) - at(x, ym, zp) + at(x, ym, zm)) / (dy * dz) : 0.0;
    if (g2 > 0.0) {
        precise const float q = gx * (hxx * gx + hxy * gy + hxz * gz) + gy * (hxy * gx + hyy * gy + hyz * gz) + gz * (hxz * gx + hyz * gy + hzz * gz);
        f[2] = q / g2;
    }
    if (pc.entropy.z > 0.0) {
        const uint rad = pc.run.w;
        const uint x0 = x >= rad ? x - rad : 0u, x1 = min(nx - 1u, x + rad);
        const uint y0 = y >= rad ? y - rad : 0u, y1 = min(ny - 1u, y + rad);
        const uint z0 = z >= rad ? z - rad : 0u, z1 = min(nz - 1u, z + rad);
        const int bins = int(pc.entropy.y);
        uint hist[64];
        for (int b = 0; b < bins; ++b) hist[b] = 0u;
        // One pass: moments of d = v - c about the centre value (small numbers, so float keeps
        // them), the central moments from them, and the histogram in the same loop.
        const float c = f[0];
        precise float s1 = 0.0, s2 = 0.0, s3 = 0.0, s4 = 0.0;
        for (uint k = z0; k <= z1; ++k)
            for (uint j = y0; j <= y1; ++j)
                for (uint l = x0; l <= x1; ++l) {
                    const float s = at(l, j, k);
                    precise const float d = s - c;
                    precise const float d2 = d * d;
                    s1 += d;
                    s2 += d2;
                    s3 += d2 * d;
                    s4 += d2 * d2;
                    precise const float scaled = (s - pc.spacing.w) * pc.entropy.x;
                    hist[max(min(bins - 1, int(scaled)), 0)] += 1u;
                }
        const float count = float((x1 - x0 + 1u) * (y1 - y0 + 1u) * (z1 - z0 + 1u));
        precise const float mu = s1 / count, e2 = s2 / count, e3 = s3 / count, e4 = s4 / count;
        precise const float mean = c + mu;
        precise const float var = max(e2 - mu * mu, 0.0);
        const float sd = sqrt(var);
        precise const float m3 = e3 - 3.0 * mu * e2 + 2.0 * mu * mu * mu;
        precise const float m4 = e4 - 4.0 * mu * e3 + 6.0 * mu * mu * e2 - 3.0 * mu * mu * mu * mu;
        f[3] = mean;
        f[4] = sd;
        precise float plogp = 0.0;
        for (int b = 0; b < bins; ++b)
            if (hist[b] > 0u) {
                const float cb = float(hist[b]);
                plogp += cb * log2(cb);
            }
        f[5] = log2(count) - plogp / count;
        if (sd > 0.0) {
            f[6] = m3 / (var * sd);
            f[7] = m4 / (var * var);
        }
    }
    const uint columns = pc.run.z;
    for (uint c = 0u; c < columns; ++c) features[r * columns + c] = f[c < 4u ? pc.order0[c] : pc.order1[c - 4u]];
}
