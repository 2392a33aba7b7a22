#pragma once
// The global opacity level of an optimised TF, chosen after Newton.
//
// D_JS compares visibility *distributions*: while rays rarely saturate, it hardly changes
// when every opacity grows together, and Newton (each bin moving by at most s per iteration)
// leaves the level about where its start put it. On a small or thin volume that is a TF too
// faint to read. So the optical depth of every bin is scaled together, as a denser medium
// (alpha -> 1 - (1 - alpha)^k), for k = sqrt(2), 2, 2 sqrt(2), ... up to a bound, for as long
// as D_JS stays no worse than that of the TF Newton found. The TF written and rendered is the
// scaled one, and the D_JS reported for it is measured on it: visibility and rendering agree.
#include <functional>
#include <vector>

#include "compute/autotf/optimize.hpp"

namespace vistf {

/// auto: the largest scale the rule above allows (up to kMaxOpacityScale).
inline constexpr double kAutoOpacityScale = 0;
inline constexpr double kMaxOpacityScale = 16;

struct OpacityLevel {
    double scale = 1;            ///< k, the optical-depth factor applied to every bin
    std::vector<float> opacity;  ///< per bin, uncorrected, after scaling
    double js_divergence = 0;    ///< D_JS of `opacity`: of what is shown
    VisibilityBins visibility;   ///< observed with `opacity`
    int evaluations = 0;         ///< visibility evaluations the choice took
};

/// alpha -> 1 - (1 - alpha)^k for each bin.
std::vector<float> scaled_optical_depth(const std::vector<float>& alpha, double k);

/// `scale`: kAutoOpacityScale (the rule above), or a fixed k >= 1 (1: the TF as optimised, the
/// thesis's form). `observe` and `step_voxels` as for optimize_opacity; `on_evaluation` is
/// called before each visibility evaluation (progress, cancellation).
OpacityLevel choose_opacity_level(const std::function<VisibilityBins(const std::vector<float>&)>& observe, const NewtonResult& optimised,
                                  const std::vector<double>& q, double step_voxels, double scale, const std::function<void()>& on_evaluation = {});

}  // namespace vistf
