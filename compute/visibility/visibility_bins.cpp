#include "compute/visibility/visibility_bins.hpp"

#include <algorithm>
#include <cmath>

namespace vistf {

double VisibilityBins::total_vis() const {
    double s = 0;
    for (double v : vis) s += v;
    return s;
}

std::vector<double> VisibilityBins::distribution() const {
    const double total = total_vis();
    std::vector<double> p(vis.size(), 0.0);
    if (total > 0)
        for (std::size_t i = 0; i < vis.size(); ++i) p[i] = vis[i] / total;
    return p;
}

std::vector<float> corrected_opacity(const std::vector<float>& alpha, double step) {
    std::vector<float> out(alpha.size());
    for (std::size_t i = 0; i < alpha.size(); ++i)
        out[i] = alpha[i] > 0 ? static_cast<float>(1.0 - std::pow(1.0 - std::clamp(alpha[i], 0.0f, 1.0f), step)) : 0.0f;
    return out;
}

}  // namespace vistf
