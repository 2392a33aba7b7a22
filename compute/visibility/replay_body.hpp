#pragma once
// One ray of the visibility replay (shaders/visibility_replay.comp, one invocation; host_replay.cpp,
// one ray): its recorded bin runs read from the linked 16-word blocks, composited per sample,
// (1 - alpha_in) summed per run in 2^-24 fixed point and flushed once per run. One CUDA thread
// per ray (compute/visibility/replay_cuda.cu, flush = a 64-bit atomicAdd); built by the host
// compiler it is the twin that tests/cuda runs as a grid loop against replay_runs_on_host.
// Integer sums commute, so any order of flushes gives the same sums bit for bit.
#include <cstddef>
#include <cstdint>

#include "compute/visibility/visibility_bins.hpp"
#include "engine/util/host_device.hpp"

namespace vistf {

inline constexpr std::uint32_t kNoBlock = 0xffffffffu;  ///< a ray without runs, or the end of its chain
inline constexpr std::uint32_t kRunsPerBlock = 15;      ///< a block: 15 runs (0 ends a partly filled one), then the next block

/// One run of `length` samples of opacity `alpha` behind `acc` (the ray's accumulated opacity,
/// advanced): (1 - acc) summed per sample into `e` in fixed point. True when the ray reached
/// `early_termination` and stops. The arithmetic of every replay: shader, host, CUDA.
VISTF_HD inline bool replay_run(float alpha, std::uint32_t length, float early_termination, float& acc, std::uint64_t& e) {
    for (std::uint32_t k = 0; k < length; ++k) {
        const float transparency = 1.0f - acc;
        const float contribution = transparency * alpha;  // rounded before the add, as `precise` in the shader
        e += to_fixed(transparency);
        acc += contribution;
        if (acc >= early_termination) return true;
    }
    return false;
}

/// Ray `ray`: heads[ray] its first block; `opacity` the step-corrected opacity per bin;
/// flush(bin, e) receives each run's sum. Stops at `early_termination` accumulated opacity.
template <class Flush>
VISTF_HD inline void replay_ray_body(const std::uint32_t* heads, const std::uint32_t* blocks, const float* opacity, std::uint32_t ray,
                                     float early_termination, Flush&& flush) {
    float acc = 0.0f;
    std::uint32_t block = heads[ray], slot = 0;
    while (block != kNoBlock) {
        if (slot == kRunsPerBlock) {  // on to the ray's next block
            block = blocks[static_cast<std::size_t>(block) * 16 + kRunsPerBlock];
            slot = 0;
            continue;
        }
        const std::uint32_t run = blocks[static_cast<std::size_t>(block) * 16 + slot++];
        if (run == 0) break;  // the end of a partly filled last block
        const std::uint32_t bin = run >> 16;
        std::uint64_t e = 0;
        const bool done = replay_run(opacity[bin], run & 0xffffu, early_termination, acc, e);
        flush(bin, e);
        if (done) return;
    }
}

}  // namespace vistf
