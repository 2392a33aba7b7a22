#include "compute/ncut/ncut_images.hpp"

#include <algorithm>
#include <cmath>

namespace vistf {

std::array<float, 3> ncut_label_colour(int label) {
    // Golden-angle hues: neighbouring labels get clearly different colours.
    const double h = std::fmod(label * 137.508, 360.0) / 60.0, s = 0.65, v = 0.95;
    const double c = v * s, x = c * (1 - std::fabs(std::fmod(h, 2.0) - 1)), m = v - c;
    double r = 0, g = 0, b = 0;
    switch (static_cast<int>(h)) {
        case 0: r = c; g = x; break;
        case 1: r = x; g = c; break;
        case 2: g = c; b = x; break;
        case 3: g = x; b = c; break;
        case 4: r = x; b = c; break;
        default: r = c; b = x; break;
    }
    return {static_cast<float>(r + m), static_cast<float>(g + m), static_cast<float>(b + m)};
}

std::vector<std::uint8_t> ncut_label_rgba(int w, int h, const std::vector<int>& labels) {
    std::vector<std::uint8_t> rgba(4 * static_cast<std::size_t>(w) * h, 255);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * w + x;
            const int l = labels[i];
            std::array<float, 3> c{0, 0, 0};
            if (l >= 0) {
                c = ncut_label_colour(l);
                const bool boundary = (x + 1 < w && labels[i + 1] >= 0 && labels[i + 1] != l) ||
                                      (y + 1 < h && labels[i + static_cast<std::size_t>(w)] >= 0 && labels[i + static_cast<std::size_t>(w)] != l);
                if (boundary) c = {0.1f, 0.1f, 0.1f};
            }
            for (int k = 0; k < 3; ++k) rgba[4 * i + k] = static_cast<std::uint8_t>(std::lround(c[k] * 255));
        }
    return rgba;
}

std::vector<std::uint8_t> ncut_overlay_rgba(const io::Map2D& map, const std::vector<int>& labels) {
    const int w = map.width, h = map.height;
    double lo = 1e300, hi = -1e300;
    for (double v : map.values)
        if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    const double span = hi > lo ? hi - lo : 1.0;
    const auto label = [&](int x, int y) { return x < 0 || y < 0 || x >= w || y >= h ? -1 : labels[static_cast<std::size_t>(y) * w + x]; };
    std::vector<std::uint8_t> rgba(4 * static_cast<std::size_t>(w) * h, 255);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * w + x;
            const int l = labels[i];
            const auto other = [&](int ox, int oy) { const int o = label(ox, oy); return o >= 0 && o != l; };
            const bool edge = l >= 0 && (other(x + 1, y) || other(x - 1, y) || other(x, y + 1) || other(x, y - 1));
            const double v = std::isfinite(map.values[i]) ? (map.values[i] - lo) / span : 0.0;
            const auto grey = static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255));
            rgba[4 * i] = edge ? 230 : grey;
            rgba[4 * i + 1] = edge ? 30 : grey;
            rgba[4 * i + 2] = edge ? 30 : grey;
        }
    return rgba;
}

}  // namespace vistf
