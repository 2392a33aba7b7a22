#include "compute/rules/template_fit.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "compute/autotf/optimize.hpp"

namespace vistf {

std::vector<std::vector<double>> attribute_histograms(const std::vector<std::uint32_t>& bins, const std::vector<std::uint8_t>& background, int attributes,
                                                      int value_bins) {
    if (background.size() != bins.size()) throw std::invalid_argument("attribute_histograms: one background flag per voxel");
    std::vector<std::vector<double>> h(static_cast<std::size_t>(attributes), std::vector<double>(static_cast<std::size_t>(value_bins), 0.0));
    std::size_t counted = 0;
    for (std::size_t i = 0; i < bins.size(); ++i) {
        if (background[i]) continue;
        ++counted;
        for (int c = 0; c < attributes; ++c) h[c][std::min<std::uint32_t>((bins[i] >> (8 * c)) & 0xffu, static_cast<std::uint32_t>(value_bins - 1))] += 1;
    }
    if (counted > 0)
        for (auto& row : h)
            for (double& v : row) v /= static_cast<double>(counted);
    return h;
}

double target_share(const std::vector<std::uint8_t>& target, const std::vector<std::uint8_t>& background) {
    std::size_t inside = 0, found = 0;
    for (std::size_t i = 0; i < target.size(); ++i) {
        if (background[i]) continue;
        ++inside;
        found += target[i] != 0;
    }
    return inside ? static_cast<double>(found) / static_cast<double>(inside) : 0.0;
}

TemplateFit template_fit(const RuleTemplate& t, const std::vector<std::vector<double>>& histograms, double share) {
    if (!t.training) throw std::invalid_argument("template_fit: the template has no training profile");
    const auto& trained = t.training->attribute_histograms;
    if (trained.size() != histograms.size() || trained.size() != t.attributes.attributes.size())
        throw std::invalid_argument("template_fit: one histogram per attribute");
    TemplateFit fit;
    fit.target_share = share;
    fit.training_target_share = t.training->target_share;
    for (std::size_t a = 0; a < trained.size(); ++a) {
        const double d = js_divergence(trained[a], histograms[a]);
        fit.attributes.push_back({t.attributes.attributes[a], d});
        fit.poor = fit.poor || d > kTemplateFitMaxDivergence;
    }
    const double lo = fit.training_target_share / kTemplateFitMaxShareRatio, hi = fit.training_target_share * kTemplateFitMaxShareRatio;
    fit.poor = fit.poor || share < lo || share > hi;
    return fit;
}

std::vector<std::string> template_fit_warnings(const TemplateFit& fit) {
    std::vector<std::string> out;
    std::string far;
    for (const auto& a : fit.attributes)
        if (a.js_divergence > kTemplateFitMaxDivergence) {
            char buf[96];
            std::snprintf(buf, sizeof buf, "%s%s (D_JS %.3f)", far.empty() ? "" : ", ", attribute_name(a.attribute), a.js_divergence);
            far += buf;
        }
    char buf[600];
    if (!far.empty()) {
        std::snprintf(buf, sizeof buf,
                      "the volume's attributes are distributed unlike the learning volume's: %s, above %.2f; the template may find other tissue "
                      "(label two or three slices of this volume and learn rules on it, or apply with --labels and --refine learned)",
                      far.c_str(), kTemplateFitMaxDivergence);
        out.emplace_back(buf);
    }
    const double lo = fit.training_target_share / kTemplateFitMaxShareRatio, hi = fit.training_target_share * kTemplateFitMaxShareRatio;
    if (fit.target_share < lo || fit.target_share > hi) {
        std::snprintf(buf, sizeof buf,
                      "the target is %.1f%% of the non-background voxels, %.1f%% when the template was learned (more than %.0fx apart): "
                      "check the refinement picture, and learn rules on this volume if it is not the tissue you labelled",
                      100 * fit.target_share, 100 * fit.training_target_share, kTemplateFitMaxShareRatio);
        out.emplace_back(buf);
    }
    return out;
}

}  // namespace vistf
