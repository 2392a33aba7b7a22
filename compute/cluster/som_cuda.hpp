#pragma once
// The SOM's CUDA fast path (issue 37), built only with VISTF_CUDA (som_cuda.cu): the BMU
// search and the online steps on an NVIDIA GPU, on host arrays (copied to the device and
// back). Their per-thread bodies are som_bmu_body.hpp and som_online_body.hpp, tested on the
// CPU in every build (tests/cuda); these wrappers run only on a GPU. Plain C++ on purpose:
// its callers need no CUDA header. Failures throw DeviceError naming the CUDA call.
#include <cstddef>
#include <cstdint>

#include "compute/cluster/som_bmu_body.hpp"

namespace vistf::cuda {

/// Per sample s (count x dims `samples`), its two nearest of `neurons` (neurons x dims
/// `weights`) into out[s]: som_bmu_reference's result.
void som_bmu(const float* samples, std::size_t count, const float* weights, std::uint32_t neurons, int dims, BmuPair* out);

/// The online steps of som_online_reference on the m x m map `weights` (updated in place):
/// step s trains on sample sample_of[s] with eta[s] and sigma[s]; `bmus` (may be null)
/// receives each step's BMU. All steps in one cooperative launch, two grid-wide syncs a step.
struct OnlineStepsView {
    const std::uint32_t* sample_of;
    const float *eta, *sigma;
    std::size_t count;
};
void som_online(float* weights, int m, int dims, const float* samples, std::size_t sample_count, const OnlineStepsView& steps, float negligible,
                float reach_factor, std::uint32_t* bmus);

}  // namespace vistf::cuda
