#version 450
// The thesis's online SOM (Wang, Chapter 4), one training step after another in a single
// workgroup: the best-matching unit over all neurons (ties to the lowest index), then
// w += eta h (x - w) for the neurons within reach, h = k(dr) k(dc), k(d) = exp(-d^2 / 2 sigma^2).
// Reference: compute/cluster/som_online.cpp (som_online_reference), operation for operation.
layout(local_size_x_id = 0, local_size_y_id = 1, local_size_z_id = 2) in;

layout(std430, binding = 0) coherent buffer Weights { float w[]; };        // m*m x dims; written and read by every invocation
layout(std430, binding = 1) readonly buffer Samples { float x[]; };        // count x dims
layout(std430, binding = 2) readonly buffer Steps { uint sample_of[]; };   // per step
layout(std430, binding = 3) readonly buffer Rates { vec2 rate[]; };        // per step: eta, sigma
layout(std430, binding = 4) writeonly buffer Bmus { uint bmu_of[]; };      // per step

layout(push_constant) uniform Push {
    uint m, dims, first, count;
    float negligible, reach_factor;
} pc;

const uint kGroup = 256u;  // must equal the specialised local size (som_online.cpp)
shared float kernel[1024];
shared float best_d[kGroup];
shared uint best_i[kGroup];

// exp(x), x <= 0: 2^(x log2 e) by range reduction and a degree-7 polynomial (kernel_exp in C++).
float kernel_exp(float v) {
    precise const float t = max(v * 1.44269504, -126.0);
    const float n = floor(t);
    precise const float f = t - n;
    precise float p = 1.53527e-05;
    p = p * f + 0.000154035304;
    p = p * f + 0.00133335581;
    p = p * f + 0.00961812911;
    p = p * f + 0.0555041087;
    p = p * f + 0.240226507;
    p = p * f + 0.693147181;
    p = p * f + 1.0;
    return ldexp(p, int(n));
}

void main() {
    const uint lid = gl_LocalInvocationID.x;
    const uint m = pc.m, dims = pc.dims, n = m * m;
    for (uint s = pc.first; s < pc.first + pc.count; ++s) {
        const uint j = sample_of[s];
        float xs[8];
        for (uint k = 0u; k < dims; ++k) xs[k] = x[j * dims + k];
        float bd = 3.40282347e38;
        uint bi = 0xffffffffu;
        for (uint i = lid; i < n; i += kGroup) {
            precise float d = 0.0;
            for (uint k = 0u; k < dims; ++k) {
                precise const float e = xs[k] - w[i * dims + k];
                d += e * e;
            }
            if (d < bd) {
                bd = d;
                bi = i;
            }
        }
        best_d[lid] = bd;
        best_i[lid] = bi;
        barrier();
        for (uint stride = kGroup / 2u; stride > 0u; stride >>= 1u) {
            if (lid < stride) {
                const float od = best_d[lid + stride];
                const uint oi = best_i[lid + stride];
                if (od < best_d[lid] || (od == best_d[lid] && oi < best_i[lid])) {
                    best_d[lid] = od;
                    best_i[lid] = oi;
                }
            }
            barrier();
        }
        const uint bmu = best_i[0];
        const float eta = rate[s].x, sigma = rate[s].y;
        precise const float reach_f = ceil(sigma * pc.reach_factor);
        const int reach = min(int(m) - 1, int(reach_f));
        precise const float two_s2 = 2.0 * sigma * sigma;
        for (int d = int(lid); d <= reach; d += int(kGroup)) {
            precise const float q = -float(d * d) / two_s2;
            kernel[d] = kernel_exp(q);
        }
        barrier();
        const int br = int(bmu / m), bc = int(bmu % m);
        const int r0 = max(0, br - reach), r1 = min(int(m) - 1, br + reach), c0 = max(0, bc - reach), c1 = min(int(m) - 1, bc + reach);
        const uint width = uint(c1 - c0 + 1), box = uint(r1 - r0 + 1) * width;
        for (uint q = lid; q < box; q += kGroup) {
            const int r = r0 + int(q / width), c = c0 + int(q % width);
            precise const float h = kernel[abs(r - br)] * kernel[abs(c - bc)];
            if (h < pc.negligible) continue;
            precise const float g = eta * h;
            const uint base = (uint(r) * m + uint(c)) * dims;
            for (uint k = 0u; k < dims; ++k) {
                precise const float v = w[base + k];
                w[base + k] = v + g * (xs[k] - v);
            }
        }
        if (lid == 0u) bmu_of[s] = bmu;
        memoryBarrierBuffer();
        barrier();
    }
}
