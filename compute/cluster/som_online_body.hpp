#pragma once
// The pieces of one online-SOM step (som_online.hpp) that one GPU thread does: its share of
// the BMU search, the rule that combines shares, the neighbourhood kernel and one neuron's
// update. compute/cluster/som_cuda.cu runs them in a cooperative launch; built by the host
// compiler they are the twin that tests/cuda runs as a grid loop against
// som_online_reference, to the bit. The arithmetic is som_online.cpp's and
// shaders/som_online.comp's operation for operation (no FMA on either side).
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "compute/cluster/som_bmu_body.hpp"
#include "engine/util/host_device.hpp"

namespace vistf {

/// exp(x) for x <= 0 to 4e-6 relative: 2^(x log2 e) by range reduction and a degree-7
/// polynomial; shaders/som_online.comp's kernel_exp, and what kernel_exp (som_online.hpp) calls.
VISTF_HD inline float kernel_exp_body(float x) {
    const float scaled = x * 1.44269504f;
    const float t = scaled < -126.0f ? -126.0f : scaled;  // std::max(scaled, -126): the same pick
    const float n = floorf(t);
    const float f = t - n;
    float p = 1.53527e-05f;
    p = p * f + 0.000154035304f;
    p = p * f + 0.00133335581f;
    p = p * f + 0.00961812911f;
    p = p * f + 0.0555041087f;
    p = p * f + 0.240226507f;
    p = p * f + 0.693147181f;
    p = p * f + 1.0f;
    return ldexpf(p, static_cast<int>(n));
}

/// Neighbourhood weights below this are not applied.
inline constexpr float kOnlineNegligible = 1e-6f;

/// A candidate BMU; i == kNoNeuron for a share with no neuron.
struct NeuronDistance {
    float d;
    std::uint32_t i;
};
inline constexpr std::uint32_t kNoNeuron = 0xffffffffu;

/// One thread's share of the search: neurons begin, begin + stride, ... < n, the strictly
/// nearer one winning (so the lowest index among equals).
VISTF_HD inline NeuronDistance som_online_search(const float* x, const float* weights, std::uint32_t n, int dims, std::uint32_t begin,
                                                 std::uint32_t stride) {
    NeuronDistance b{3.40282347e38f, kNoNeuron};
    for (std::uint32_t i = begin; i < n; i += stride) {
        const float d = som_squared_distance(x, weights + static_cast<std::size_t>(i) * dims, dims);
        if (d < b.d) b = {d, i};
    }
    return b;
}

/// Whether a beats b: nearer, or as near with a lower index. A total order, so shares may be
/// combined in any grouping (a tree in CUDA, worker order in som_online.cpp) with one result.
VISTF_HD inline bool som_online_better(NeuronDistance a, NeuronDistance b) { return a.d < b.d || (a.d == b.d && a.i < b.i); }

/// How far from the BMU the step reaches: ceil(sigma x reach_factor), at most m - 1.
VISTF_HD inline int som_online_reach(float sigma, float reach_factor, int m) {
    const int r = static_cast<int>(ceilf(sigma * reach_factor));
    return r < m - 1 ? r : m - 1;
}

/// k(d) = exp(-d^2 / (2 sigma^2)) for the grid offset d.
VISTF_HD inline float som_online_kernel(int d, float sigma) {
    const float two_s2 = 2.0f * sigma * sigma;
    return kernel_exp_body(-static_cast<float>(d * d) / two_s2);
}

/// The neurons a step may touch: rows r0..r1, columns c0..c1 around the BMU (br, bc).
struct SomBox {
    int br, bc, r0, r1, c0, c1;
    VISTF_HD int width() const { return c1 - c0 + 1; }
    VISTF_HD int size() const { return r1 < r0 ? 0 : (r1 - r0 + 1) * width(); }
};
VISTF_HD inline SomBox som_online_box(std::uint32_t bmu, int reach, int m) {
    SomBox b;
    if (bmu == kNoNeuron) return {0, 0, 0, -1, 0, -1};  // no neuron was nearer than FLT_MAX (NaN features): nothing moves
    b.br = static_cast<int>(bmu / static_cast<std::uint32_t>(m));
    b.bc = static_cast<int>(bmu % static_cast<std::uint32_t>(m));
    b.r0 = b.br - reach < 0 ? 0 : b.br - reach;
    b.r1 = b.br + reach > m - 1 ? m - 1 : b.br + reach;
    b.c0 = b.bc - reach < 0 ? 0 : b.bc - reach;
    b.c1 = b.bc + reach > m - 1 ? m - 1 : b.bc + reach;
    return b;
}

/// Neuron q of the box (row-major in it): w += eta h (x - w) where h = k(dr) k(dc) is not
/// below `negligible`. `kernel` holds k(0..reach).
VISTF_HD inline void som_online_update(float* weights, const float* x, const float* kernel, const SomBox& box, int q, int m, int dims, float eta,
                                       float negligible) {
    const int r = box.r0 + q / box.width(), c = box.c0 + q % box.width();
    const int dr = r > box.br ? r - box.br : box.br - r, dc = c > box.bc ? c - box.bc : box.bc - c;
    const float h = kernel[dr] * kernel[dc];
    if (h < negligible) return;
    const float g = eta * h;
    float* w = weights + (static_cast<std::size_t>(r) * m + c) * dims;
    for (int k = 0; k < dims; ++k) w[k] = w[k] + g * (x[k] - w[k]);
}

}  // namespace vistf
