#pragma once
// The visibility replay's CUDA fast path (issue 37), built only with VISTF_CUDA
// (replay_cuda.cu): one thread per ray over the linked blocks of runs that
// visibility_runs.comp records. Its per-ray body is replay_body.hpp, tested on the CPU in
// every build (tests/cuda). The runs are copied to CUDA once, after the Vulkan recording
// pass, and replayed for every opacity table; sharing them by interop instead is still to
// come. Plain C++: callers need no CUDA header. Failures throw DeviceError naming the call.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace vistf::cuda {

/// One chunk of consecutive views' runs, resident on the CUDA device.
class CudaReplay {
public:
    /// Ray r starts at block heads[r] of `blocks` (16 words each) and stops at
    /// termination[r / rays_per_view]; one termination per view of the chunk.
    CudaReplay(std::span<const std::uint32_t> heads, std::span<const std::uint32_t> blocks, const std::vector<float>& termination,
               std::uint32_t rays_per_view);
    ~CudaReplay();
    CudaReplay(const CudaReplay&) = delete;
    CudaReplay& operator=(const CudaReplay&) = delete;
    /// Adds e per bin (2^-24 fixed point) for the step-corrected `opacity` (one per bin, the
    /// no-data bin included) into sums[0..opacity.size()).
    void add(const std::vector<float>& opacity, std::uint64_t* sums);

private:
    struct State;
    std::unique_ptr<State> s_;
};

}  // namespace vistf::cuda
