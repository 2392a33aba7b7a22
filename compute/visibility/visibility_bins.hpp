#pragma once
// Observed visibility per intensity x gradient-magnitude bin: what the ray casting of
// compute/visibility measures and what the host's Newton method (compute/autotf) consumes.
// Host-only: no Vulkan here.
#include <cstdint>
#include <vector>

#include "engine/util/host_device.hpp"

namespace vistf {

struct VisibilityBins {
    std::uint32_t intensity_bins = 256, gradient_bins = 16;
    std::vector<double> vis, e;  ///< per bin, intensity fastest
    double total_vis() const;
    /// p(b) = vis(b) / sum vis (eq. 3.6).
    std::vector<double> distribution() const;
};

/// The 2^-24 fixed point of every sample's (1 - alpha_in) in the 64-bit e sums, as to_fixed
/// in shaders/common/fixed_point.glsl: (value * 2^24 + 0.5) in float, truncated.
inline constexpr double kFixedOne = 16777216.0;
/// VISTF_HD: the CUDA replay (compute/visibility/replay_body.hpp) rounds the same way.
VISTF_HD inline std::uint32_t to_fixed(float value) { return static_cast<std::uint32_t>(value * 16777216.0f + 0.5f); }

/// Per-bin opacity corrected for the step: alpha' = 1 - (1 - alpha)^step.
std::vector<float> corrected_opacity(const std::vector<float>& alpha, double step);

}  // namespace vistf
