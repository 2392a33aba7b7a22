#pragma once
// The thesis's online SOM (Wang, Chapter 4), one sample at a time: the best-matching unit over
// all neurons (ties to the lowest index), then w_i += eta h (x - w_i) for the neurons within
// reach of it, h = k(dr) k(dc) with k(d) = exp(-d^2 / 2 sigma^2) over the grid offsets, where
// h is not negligible (>= 1e-6). Each step's eta and sigma are given (som.cpp's schedule).
// GPU kernel: shaders/som_online.comp runs the steps in one workgroup, many steps per
// dispatch and many dispatches per command buffer (a dependent dispatch costs ~25 us on
// lavapipe); som_online_reference is its C++ twin. Both take exp from kernel_exp, the same
// polynomial in both, so that they agree exactly on lavapipe.
#include <cstdint>
#include <memory>
#include <vector>

#include "compute/cluster/som.hpp"
#include "engine/gpu/context.hpp"

namespace vistf {

/// One run of training steps.
struct OnlineSteps {
    std::vector<std::uint32_t> sample;  ///< per step: the sample's row
    std::vector<float> eta, sigma;      ///< per step
};

/// exp(x) for x <= 0 to 4e-6 relative: 2^(x log2 e) by range reduction and a degree-7 polynomial.
float kernel_exp(float x);

/// The reach of a step, ceil(sigma x this) grid cells: where the kernel falls below 1e-6
/// (kOnlineNegligible), the weights are not touched. The value every implementation uses.
float som_online_reach_factor();

/// Runs `steps` on `som`; `bmus` (may be null) receives each step's BMU.
void som_online_reference(Som& som, const std::vector<float>& samples, const OnlineSteps& steps, std::vector<std::uint32_t>* bmus = nullptr);
/// The same steps by the CUDA kernel, one cooperative launch (a VISTF_CUDA build on an NVIDIA
/// GPU; else DeviceError). `samples` holds `count` rows.
void som_online_cuda(Som& som, const std::vector<float>& samples, std::size_t count, const OnlineSteps& steps,
                     std::vector<std::uint32_t>* bmus = nullptr);

/// The weights live on the GPU between runs.
class GpuOnlineSom {
public:
    /// `samples`: count x som.dims.
    GpuOnlineSom(const gpu::Context& ctx, const Som& initial, const std::vector<float>& samples, std::size_t count);
    ~GpuOnlineSom();
    GpuOnlineSom(const GpuOnlineSom&) = delete;
    GpuOnlineSom& operator=(const GpuOnlineSom&) = delete;
    /// Records the steps `steps_per_dispatch` at a time into one submission. On lavapipe
    /// (Mesa 22.3) a dispatch looping over ~400 or more steps chose wrong BMUs; at 64 every step
    /// matches the reference (OnlineSomMatchesReferenceOnALargerMap), and 64 steps per dispatch
    /// cost no measurable time.
    void run(const OnlineSteps& steps, std::vector<std::uint32_t>* bmus = nullptr, std::uint32_t steps_per_dispatch = 64);
    /// The current weights into som.weights.
    void download(Som& som) const;

private:
    struct State;
    std::unique_ptr<State> s_;
};

}  // namespace vistf
