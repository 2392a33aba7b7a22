#pragma once
// Opacity per IGM bin by Newton's method on the Jensen-Shannon divergence between the
// observed visibility distribution p (GPU ray casting, compute/visibility) and a target q.
//
// Diagonal approximations, under the independence assumption vis_i ~ alpha_i e_i:
//   dD/dp_i      = 1/2 log2(2 p_i / (p_i + q_i))
//   d2D/dp_i2    = q_i / (2 ln2 p_i (p_i + q_i))
//   dp_i/dalpha_i = (e_i / V)(1 - p_i)      (V = sum vis; e_i as observed, so alpha_i = 0 works)
//   g_i = dD/dp_i dp_i/dalpha_i,  h_i = d2D/dp_i2 (dp_i/dalpha_i)^2
//   alpha_i <- clamp(alpha_i - step_i, alpha_min, 1);  q_i = 0 bins get alpha_i = 0,
// where the step of eq. 3.13 is read in one of two ways (the thesis's text was not at hand):
//   limit (default): step_i = clamp(g_i / h_i, -s, s), the full diagonal Newton step with
//                    each opacity moving by at most s per iteration (a trust region);
//   scale:           step_i = s g_i / h_i, a damped Newton step.
// With s = 0.05 and 10 iterations, `limit` brings D_JS below 0.1 on 8 of the 10 CT/MR
// volumes of ../shared/data; `scale` leaves it at 0.16-0.30 (it needs s ~ 0.3 for that).
// (The thesis's eqs. 3.13, 3.20 and 3.21; see the issue note on how they were read.)
#include <functional>
#include <string>
#include <vector>

#include "compute/visibility/visibility_bins.hpp"

namespace vistf {

/// Jensen-Shannon divergence with base-2 logs (0 <= D <= 1).
double js_divergence(const std::vector<double>& p, const std::vector<double>& q);

struct NewtonParams {
    enum class StepRule { limit, scale };  ///< parse_step_rule, step_rule_name
    int iterations = 10;
    double step = 0.05;       ///< s in the update
    StepRule rule = StepRule::limit;
    double tolerance = 0;     ///< stop when D_JS changes by less (0: run all iterations)
    double alpha_min = 1e-4;  ///< floor for bins with q > 0, so they can recover
    /// Called after each evaluation with its index (0: the initial TF) and D_JS: progress.
    std::function<void(int, double)> on_evaluation;
};

/// "limit" or "scale"; throws OptionError naming {step-rule}.
NewtonParams::StepRule parse_step_rule(const std::string& name);
const char* step_rule_name(NewtonParams::StepRule rule);

struct NewtonResult {
    std::vector<float> opacity;        ///< per bin, uncorrected (per reference length)
    std::vector<double> js_divergence; ///< one per evaluation, the initial one first
    VisibilityBins final_visibility;
    VisibilityBins initial_visibility;
};

/// Gradient and diagonal Hessian of D_JS with respect to each bin's (corrected) opacity.
void js_gradient(const VisibilityBins& vis, const std::vector<double>& q, std::vector<double>& g, std::vector<double>& h);

/// `observe(corrected opacities) -> visibility` runs the ray casting (GPU or reference);
/// `initial` are uncorrected opacities; `step_voxels` the sampling step for correction.
NewtonResult optimize_opacity(const std::function<VisibilityBins(const std::vector<float>&)>& observe, std::vector<float> initial,
                              const std::vector<double>& q, double step_voxels, const NewtonParams& params);

}  // namespace vistf
