#version 450
// Attributes of the rule-enhanced TF (Wang, Chapter 5), one invocation per voxel of a z-slab:
// intensity, gradient magnitude, local standard deviation and feature size (the shortest chord
// of the structure through the voxel over 13 lines).
// Reference: compute/rules/attributes.cpp (attributes_at), operation for operation.
layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;

layout(std430, binding = 0) readonly buffer Values { float values[]; };        // slices lo.. of the volume
layout(std430, binding = 1) writeonly buffer Out { float attributes[]; };      // slab voxels x columns
layout(std430, binding = 2) readonly buffer Where { uint size_where[]; };      // bit per slab voxel: compute the size

layout(push_constant) uniform Push {
    uvec4 dims;     // nx, ny, nz, lo
    uvec4 run;      // count, first, columns, z0
    vec4 spacing;   // hx, hy, hz, size tolerance
    uvec4 window;   // std radii x, y, z; size steps
    uvec4 order;    // attribute per column (0xffffffff: none)
} pc;

const ivec3 kLines[13] = ivec3[](ivec3(1, 0, 0), ivec3(0, 1, 0), ivec3(0, 0, 1), ivec3(1, 1, 0), ivec3(1, -1, 0), ivec3(1, 0, 1), ivec3(1, 0, -1),
                                 ivec3(0, 1, 1), ivec3(0, 1, -1), ivec3(1, 1, 1), ivec3(1, 1, -1), ivec3(1, -1, 1), ivec3(1, -1, -1));

float at(int x, int y, int z) { return values[uint(x) + pc.dims.x * (uint(y) + pc.dims.y * (uint(z) - pc.dims.w))]; }

bool wants(uint a) { return any(equal(pc.order, uvec4(a))); }

void main() {
    const uint r = gl_GlobalInvocationID.x + pc.run.y;
    if (r >= pc.run.x) return;
    const int nx = int(pc.dims.x), ny = int(pc.dims.y), nz = int(pc.dims.z);
    const uint i = r + pc.run.w * pc.dims.x * pc.dims.y;
    const int x = int(i % pc.dims.x), y = int((i / pc.dims.x) % pc.dims.y), z = int(i / (pc.dims.x * pc.dims.y));
    float a[4] = float[](0.0, 0.0, 0.0, 0.0);
    const float c = at(x, y, z);
    a[0] = c;
    const int xm = max(x - 1, 0), xp = min(x + 1, nx - 1), ym = max(y - 1, 0), yp = min(y + 1, ny - 1);
    const int zm = max(z - 1, 0), zp = min(z + 1, nz - 1);
    precise const float dx = float(xp - xm) * pc.spacing.x, dy = float(yp - ym) * pc.spacing.y, dz = float(zp - zm) * pc.spacing.z;
    precise const float gx = dx > 0.0 ? (at(xp, y, z) - at(xm, y, z)) / dx : 0.0;
    precise const float gy = dy > 0.0 ? (at(x, yp, z) - at(x, ym, z)) / dy : 0.0;
    precise const float gz = dz > 0.0 ? (at(x, y, zp) - at(x, y, zm)) / dz : 0.0;
    precise const float g2 = gx * gx + gy * gy + gz * gz;
    a[1] = sqrt(g2);
    if (wants(2u)) {
        // Moments of d = v - c about the centre value: small numbers, so float keeps them.
        precise float s1 = 0.0, s2 = 0.0;
        const ivec3 rad = ivec3(pc.window.xyz);
        const int x0 = max(x - rad.x, 0), x1 = min(x + rad.x, nx - 1);
        const int y0 = max(y - rad.y, 0), y1 = min(y + rad.y, ny - 1);
        const int z0 = max(z - rad.z, 0), z1 = min(z + rad.z, nz - 1);
        for (int k = z0; k <= z1; ++k)
            for (int j = y0; j <= y1; ++j)
                for (int l = x0; l <= x1; ++l) {
                    precise const float d = at(l, j, k) - c;
                    s1 += d;
                    s2 += d * d;
                }
        const float count = float((x1 - x0 + 1) * (y1 - y0 + 1) * (z1 - z0 + 1));
        precise const float mu = s1 / count, e2 = s2 / count;
        a[2] = sqrt(max(e2 - mu * mu, 0.0));
    }
    if (wants(3u) && ((size_where[r / 32u] >> (r % 32u)) & 1u) != 0u) {
        const int steps = int(pc.window.w);
        float shortest = 3.0e38;
        for (int d = 0; d < 13; ++d) {
            const ivec3 line = kLines[d];
            precise const float lx = float(line.x) * pc.spacing.x, ly = float(line.y) * pc.spacing.y, lz = float(line.z) * pc.spacing.z;
            precise const float length = sqrt(lx * lx + ly * ly + lz * lz);
            int run = 1;
            for (int sign = -1; sign <= 1; sign += 2)
                for (int s = 1; s <= steps; ++s) {
                    const ivec3 p = ivec3(x, y, z) + sign * s * line;
                    if (p.x < 0 || p.y < 0 || p.z < 0 || p.x >= nx || p.y >= ny || p.z >= nz) break;
                    if (abs(at(p.x, p.y, p.z) - c) > pc.spacing.w) break;
                    ++run;
                }
            precise const float chord = float(run) * length;
            shortest = min(shortest, chord);
        }
        a[3] = shortest;
    }
    const uint columns = pc.run.z;
    for (uint k = 0u; k < columns; ++k) attributes[r * columns + k] = a[pc.order[k]];
}
