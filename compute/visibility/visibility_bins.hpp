#pragma once
// Observed visibility per intensity x gradient-magnitude bin: what the ray casting of
// compute/visibility measures and what the host's Newton method (compute/autotf) consumes.
// Host-only: no Vulkan here.
#include <cstdint>
#include <vector>

namespace vistf {

struct VisibilityBins {
    std::uint32_t intensity_bins = 256, gradient_bins = 16;
    std::vector<double> vis, e;  ///< per bin, intensity fastest
    double total_vis() const;
    /// p(b) = vis(b) / sum vis (eq. 3.6).
    std::vector<double> distribution() const;
};

/// Per-bin opacity corrected for the step: alpha' = 1 - (1 - alpha)^step.
std::vector<float> corrected_opacity(const std::vector<float>& alpha, double step);

}  // namespace vistf
