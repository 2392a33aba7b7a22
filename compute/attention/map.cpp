#include "compute/attention/map.hpp"

#include <algorithm>
#include <cmath>

namespace vistf::attention {

Map min_max_normalized(const Map& m) {
    Map out = m;
    if (m.v.empty()) return out;
    const auto [lo, hi] = std::minmax_element(m.v.begin(), m.v.end());
    const double a = *lo, range = *hi - *lo;
    for (double& x : out.v) x = range > 0 ? (x - a) / range : 0.0;
    return out;
}

double sum(const Map& m) {
    double s = 0;
    for (double x : m.v) s += x;
    return s;
}

double mean(const Map& m) { return m.v.empty() ? 0.0 : sum(m) / static_cast<double>(m.size()); }

double sample_std(const Map& m) {
    if (m.size() < 2) return 0.0;
    const double mu = mean(m);
    double ss = 0;
    for (double x : m.v) ss += (x - mu) * (x - mu);
    return std::sqrt(ss / static_cast<double>(m.size() - 1));
}

Map resized_bilinear(const Map& m, int width, int height) {
    if (m.width == width && m.height == height) return m;
    Map out(width, height);
    const double sx = static_cast<double>(m.width) / width, sy = static_cast<double>(m.height) / height;
    for (int y = 0; y < height; ++y) {
        const double fy = std::clamp((y + 0.5) * sy - 0.5, 0.0, m.height - 1.0);
        const int y0 = static_cast<int>(fy), y1 = std::min(y0 + 1, m.height - 1);
        const double wy = fy - y0;
        for (int x = 0; x < width; ++x) {
            const double fx = std::clamp((x + 0.5) * sx - 0.5, 0.0, m.width - 1.0);
            const int x0 = static_cast<int>(fx), x1 = std::min(x0 + 1, m.width - 1);
            const double wx = fx - x0;
            out.at(x, y) = (1 - wy) * ((1 - wx) * m.at(x0, y0) + wx * m.at(x1, y0)) + wy * ((1 - wx) * m.at(x0, y1) + wx * m.at(x1, y1));
        }
    }
    return out;
}

}  // namespace vistf::attention
