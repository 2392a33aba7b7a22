#include "compute/autotf/target.hpp"

#include <cmath>

namespace vistf {

std::optional<TargetStrategy> parse_target_strategy(const std::string& name) {
    if (name == "int") return TargetStrategy::int_;
    if (name == "gmag") return TargetStrategy::gmag;
    if (name == "occ-int") return TargetStrategy::occ_int;
    if (name == "occ-gmag") return TargetStrategy::occ_gmag;
    return std::nullopt;
}

std::vector<double> target_visibility(const std::vector<double>& occ, std::uint32_t ni, const TargetParams& tp) {
    double voxels = 0;
    for (double c : occ) voxels += c;
    std::vector<double> q(occ.size(), 0.0);
    if (voxels <= 0 || ni == 0) return q;
    const std::uint32_t ng = static_cast<std::uint32_t>(occ.size() / ni);
    double sum = 0;
    for (std::size_t b = 0; b < occ.size(); ++b) {
        if (occ[b] <= 0 || occ[b] < tp.threshold * voxels) continue;  // eq. 3.8's zero-visibility threshold
        const double p_occ = occ[b] / voxels;
        const double intensity = (static_cast<double>(b % ni) + 0.5) / ni;
        const double gmag = (static_cast<double>(b / ni) + 0.5) / ng;
        const double info = -std::log(p_occ);  // eq. 3.7
        double w = 0;
        switch (tp.strategy) {
            case TargetStrategy::int_: w = info * intensity; break;
            case TargetStrategy::gmag: w = info * gmag; break;
            case TargetStrategy::occ_int: w = p_occ * intensity; break;
            case TargetStrategy::occ_gmag: w = p_occ * gmag; break;
        }
        if (tp.prior_intensity) {  // eq. 3.9, in intensity-bin units
            const double d = static_cast<double>(b % ni) - *tp.prior_intensity;
            w *= std::exp(-d * d / (2 * tp.prior_sigma * tp.prior_sigma));
        }
        q[b] = w;
        sum += w;
    }
    if (sum > 0)
        for (double& x : q) x /= sum;
    return q;
}

std::vector<float> proportional_opacity(const std::vector<double>& occurrence, std::uint32_t intensity_bins, bool by_gradient) {
    const std::size_t gradient_bins = occurrence.size() / intensity_bins;
    std::vector<float> opacity(occurrence.size());
    for (std::size_t b = 0; b < opacity.size(); ++b) {
        const double x = by_gradient ? ((b / intensity_bins) + 0.5) / static_cast<double>(gradient_bins) : ((b % intensity_bins) + 0.5) / intensity_bins;
        opacity[b] = occurrence[b] > 0 ? static_cast<float>(0.5 * x) : 0.0f;
    }
    return opacity;
}

}  // namespace vistf
