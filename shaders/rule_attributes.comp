#version 450
// Attributes of the rule-enhanced TF (Wang, Chapter 5), one invocation per voxel of a z-slab:
// intensity, gradient magnitude, local standard deviation and feature size (the shortest chord
// of the structure through the voxel over 13 lines).
// Reference: compute/rules/attributes.cpp (attributes_at), operation for operation.
#extension GL_GOOGLE_include_directive : require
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
#include "neighbourhood.glsl"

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
    const ivec3 n = ivec3(nx, ny, nz);
    a[1] = sqrt(central_differences(ivec3(x, y, z), n, pc.spacing.xyz).g2);
    if (wants(2u)) a[2] = window_statistics(ivec3(x, y, z), ivec3(pc.window.xyz), n, c, false).sd;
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
