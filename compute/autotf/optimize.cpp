#include "compute/autotf/optimize.hpp"

#include "engine/util/errors.hpp"

#include <algorithm>
#include <cmath>

namespace vistf {

NewtonParams::StepRule parse_step_rule(const std::string& name) {
    if (name == "limit") return NewtonParams::StepRule::limit;
    if (name == "scale") return NewtonParams::StepRule::scale;
    throw OptionError("{step-rule} must be limit or scale, got \"" + literal_in_option_words(name) + "\"");
}

const char* step_rule_name(NewtonParams::StepRule rule) { return rule == NewtonParams::StepRule::limit ? "limit" : "scale"; }

namespace {
constexpr double kLn2 = 0.69314718055994530942;
constexpr double kTiny = 1e-300;
}  // namespace

double js_divergence(const std::vector<double>& p, const std::vector<double>& q) {
    double d = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double m = 0.5 * (p[i] + q[i]);
        if (p[i] > 0) d += 0.5 * p[i] * std::log2(p[i] / m);
        if (q[i] > 0) d += 0.5 * q[i] * std::log2(q[i] / m);
    }
    return std::clamp(d, 0.0, 1.0);
}

void js_gradient(const VisibilityBins& vis, const std::vector<double>& q, std::vector<double>& g, std::vector<double>& h) {
    const std::vector<double> p = vis.distribution();
    const double total = vis.total_vis();
    g.assign(p.size(), 0.0);
    h.assign(p.size(), 0.0);
    if (total <= 0) return;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double dp = vis.e[i] / total * (1.0 - p[i]);
        if (dp <= 0) continue;
        const double pi = std::max(p[i], kTiny);
        g[i] = 0.5 * std::log2(2 * pi / (pi + q[i])) * dp;
        h[i] = q[i] / (2 * kLn2 * pi * (pi + q[i])) * dp * dp;
    }
}

NewtonResult optimize_opacity(const std::function<VisibilityBins(const std::vector<float>&)>& observe, std::vector<float> alpha,
                              const std::vector<double>& q, double step_voxels, const NewtonParams& np) {
    NewtonResult r;
    for (std::size_t i = 0; i < alpha.size(); ++i)
        if (q[i] <= 0) alpha[i] = 0;  // no target visibility: transparent from the start
    auto evaluate = [&](const std::vector<float>& a) {
        VisibilityBins v = observe(corrected_opacity(a, step_voxels));
        r.js_divergence.push_back(js_divergence(v.distribution(), q));
        if (np.on_evaluation) np.on_evaluation(static_cast<int>(r.js_divergence.size()) - 1, r.js_divergence.back());
        return v;
    };
    VisibilityBins vis = evaluate(alpha);
    r.initial_visibility = vis;
    std::vector<double> g, h;
    for (int it = 0; it < np.iterations; ++it) {
        js_gradient(vis, q, g, h);
        // Newton steps are in corrected opacity; convert back through the correction.
        const std::vector<float> corrected = corrected_opacity(alpha, step_voxels);
        std::vector<float> next_corrected(corrected.size());
        for (std::size_t i = 0; i < alpha.size(); ++i) {
            if (q[i] <= 0) { next_corrected[i] = 0; continue; }
            double a = corrected[i];
            if (h[i] > 0) {
                const double newton = g[i] / h[i];
                a -= np.rule == NewtonParams::StepRule::limit ? std::clamp(newton, -np.step, np.step) : np.step * newton;
            }
            next_corrected[i] = static_cast<float>(std::clamp(a, np.alpha_min, 1.0));
        }
        for (std::size_t i = 0; i < alpha.size(); ++i)
            alpha[i] = next_corrected[i] > 0 ? static_cast<float>(1.0 - std::pow(1.0 - std::min(next_corrected[i], 0.999999f), 1.0 / step_voxels)) : 0.0f;
        vis = evaluate(alpha);
        const std::size_t n = r.js_divergence.size();
        if (np.tolerance > 0 && std::fabs(r.js_divergence[n - 1] - r.js_divergence[n - 2]) < np.tolerance) break;
    }
    r.opacity = alpha;
    r.final_visibility = vis;
    return r;
}

}  // namespace vistf
