#version 450
// Local frequency distributions of the rule-enhanced TF (Wang, Chapter 5): per voxel, the
// bin counts of each attribute over its window, turned into one frequency interval per
// (attribute, value bin) group. Mode 0 writes the intervals of listed voxels (4 per word);
// mode 1 writes, per voxel of the slab, how many selected rules it satisfies.
// Reference: compute/rules/local_frequency.cpp (window_counts, interval), exactly.
layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;

layout(std430, binding = 0) readonly buffer Bins { uint bins[]; };       // slices lo.., attribute a's bin in byte a
layout(std430, binding = 1) readonly buffer Voxels { uint voxels[]; };   // mode 0: indices relative to slice lo
layout(std430, binding = 2) readonly buffer Masks { uint masks[]; };     // mode 1: per group, bit f = rule (group, f) selected
layout(std430, binding = 3) writeonly buffer Out { uint result[]; };
layout(std430, binding = 4) readonly buffer Where { uint where_bits[]; };   // mode 1: bit per slab voxel, 0 = skip (count 0)

layout(push_constant) uniform Push {
    uvec4 dims;     // nx, ny, nz, lo
    uvec4 run;      // count, first, mode, z0
    uvec4 radius;   // x, y, z, attributes
    uvec4 nbins;    // n_v, n_f, words per voxel (mode 0)
} pc;

void main() {
    const uint r = gl_GlobalInvocationID.x + pc.run.y;
    if (r >= pc.run.x) return;
    if (pc.run.z == 1u && ((where_bits[r / 32u] >> (r % 32u)) & 1u) == 0u) {
        result[r] = 0u;
        return;
    }
    const uint slice = pc.dims.x * pc.dims.y;
    const uint i = pc.run.z == 0u ? voxels[r] + pc.dims.w * slice : r + pc.run.w * slice;
    const int nx = int(pc.dims.x), ny = int(pc.dims.y), nz = int(pc.dims.z);
    const int x = int(i % pc.dims.x), y = int((i / pc.dims.x) % pc.dims.y), z = int(i / slice);
    const uint attributes = pc.radius.w, nv = pc.nbins.x, nf = pc.nbins.y, groups = attributes * nv;
    uint counts[64];
    for (uint g = 0u; g < groups; ++g) counts[g] = 0u;
    const ivec3 rad = ivec3(pc.radius.xyz);
    const int x0 = max(x - rad.x, 0), x1 = min(x + rad.x, nx - 1);
    const int y0 = max(y - rad.y, 0), y1 = min(y + rad.y, ny - 1);
    const int z0 = max(z - rad.z, 0), z1 = min(z + rad.z, nz - 1);
    for (int k = z0; k <= z1; ++k)
        for (int j = y0; j <= y1; ++j)
            for (int l = x0; l <= x1; ++l) {
                const uint b = bins[uint(l) + pc.dims.x * (uint(j) + pc.dims.y * (uint(k) - pc.dims.w))];
                for (uint a = 0u; a < attributes; ++a) counts[a * nv + ((b >> (8u * a)) & 255u)] += 1u;
            }
    const uint total = uint((x1 - x0 + 1) * (y1 - y0 + 1) * (z1 - z0 + 1));
    if (pc.run.z == 0u) {
        const uint words = pc.nbins.z;
        for (uint w = 0u; w < words; ++w) {
            uint word = 0u;
            for (uint k = 0u; k < 4u; ++k) {
                const uint g = 4u * w + k;
                if (g < groups) word |= min(nf - 1u, counts[g] * nf / total) << (8u * k);
            }
            result[r * words + w] = word;
        }
    } else {
        uint n = 0u;
        for (uint g = 0u; g < groups; ++g) n += (masks[g] >> min(nf - 1u, counts[g] * nf / total)) & 1u;
        result[r] = n;
    }
}
