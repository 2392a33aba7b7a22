#pragma once
// The SOM best-matching-unit search for one sample: one CUDA thread's work
// (compute/cluster/som_cuda.cu) and, built by the host compiler, the twin the host tests run
// as a grid loop against som_bmu_reference (tests/cuda). Exhaustive over the map, the
// squared distance summed over the features in order, as squared_distance in som.cpp and
// search_patch in shaders/som_bmu.comp; ties to the lowest index by the shader's order
// (distance, index), so the result does not depend on the order the neurons are offered in.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "engine/util/host_device.hpp"

namespace vistf {

/// A sample's two nearest neurons so far and the squared distances to them.
struct BmuPair {
    float best = INFINITY, next = INFINITY;
    std::uint32_t first = 0, second = 0;
};

/// |x - w|^2 over `dims` features, summed in feature order (no FMA: -ffp-contract=off on the
/// host, --fmad=false on the device).
VISTF_HD inline float som_squared_distance(const float* x, const float* w, int dims) {
    float d = 0.0f;
    for (int k = 0; k < dims; ++k) {
        const float e = x[k] - w[k];
        d += e * e;
    }
    return d;
}

/// Offers neuron i at squared distance d: shaders/som_bmu.comp's offer().
VISTF_HD inline void som_bmu_offer(BmuPair& b, float d, std::uint32_t i) {
    if (d < b.best || (d == b.best && i < b.first)) {
        b.next = b.best;
        b.second = b.first;
        b.best = d;
        b.first = i;
    } else if (d < b.next || (d == b.next && i < b.second)) {
        b.next = d;
        b.second = i;
    }
}

/// Sample s (row s of `samples`, count x dims) against all `neurons` rows of `weights`.
VISTF_HD inline BmuPair som_bmu_body(const float* samples, const float* weights, std::uint32_t neurons, int dims, std::uint32_t s) {
    const float* x = samples + static_cast<std::size_t>(s) * dims;
    BmuPair b;
    for (std::uint32_t i = 0; i < neurons; ++i) som_bmu_offer(b, som_squared_distance(x, weights + static_cast<std::size_t>(i) * dims, dims), i);
    return b;
}

}  // namespace vistf
