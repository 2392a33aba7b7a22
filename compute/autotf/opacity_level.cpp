#include "compute/autotf/opacity_level.hpp"

#include <cmath>

namespace vistf {

// The step correction's map: a step k times as long is a medium k times as dense.
std::vector<float> scaled_optical_depth(const std::vector<float>& alpha, double k) { return corrected_opacity(alpha, k); }

OpacityLevel choose_opacity_level(const std::function<VisibilityBins(const std::vector<float>&)>& observe, const NewtonResult& optimised,
                                  const std::vector<double>& q, double step_voxels, double scale, const std::function<void()>& on_evaluation) {
    const double newton_js = optimised.js_divergence.back();
    OpacityLevel best;
    best.opacity = optimised.opacity;
    best.js_divergence = newton_js;
    best.visibility = optimised.final_visibility;
    const auto level = [&](double k) {
        if (on_evaluation) on_evaluation();
        OpacityLevel l;
        l.scale = k;
        l.opacity = scaled_optical_depth(optimised.opacity, k);
        l.visibility = observe(corrected_opacity(l.opacity, step_voxels));
        l.js_divergence = js_divergence(l.visibility.distribution(), q);
        return l;
    };
    int evaluations = 0;
    if (scale != kAutoOpacityScale) {
        if (scale != 1) {
            best = level(scale);
            evaluations = 1;
        }
    } else {
        // Doubling in half steps; D_JS first falls or stays while occlusion is weak, then rises.
        for (int half_steps = 1; std::pow(2.0, 0.5 * half_steps) <= kMaxOpacityScale * (1 + 1e-9); ++half_steps) {
            OpacityLevel l = level(std::pow(2.0, 0.5 * half_steps));
            ++evaluations;
            if (l.js_divergence > newton_js) break;
            best = std::move(l);
        }
    }
    best.evaluations = evaluations;
    return best;
}

}  // namespace vistf
