#include "compute/cluster/cluster_images.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace vistf {

namespace {

// Cold (dark blue) -> cyan -> yellow -> hot (red), t in [0, 1].
std::array<float, 3> hot_to_cold(double t) {
    static const std::array<std::array<float, 3>, 5> stops{{{0.05f, 0.05f, 0.45f}, {0.0f, 0.6f, 0.9f}, {0.5f, 0.9f, 0.5f}, {1.0f, 0.85f, 0.1f}, {0.85f, 0.1f, 0.05f}}};
    t = std::clamp(t, 0.0, 1.0) * (stops.size() - 1);
    const auto i = std::min<std::size_t>(static_cast<std::size_t>(t), stops.size() - 2);
    const auto f = static_cast<float>(t - static_cast<double>(i));
    std::array<float, 3> c{};
    for (int k = 0; k < 3; ++k) c[k] = stops[i][k] + f * (stops[i + 1][k] - stops[i][k]);
    return c;
}

bool on_boundary(const std::vector<int>& labels, int m, int r, int c) {
    const int l = labels[static_cast<std::size_t>(r) * m + c];
    return (c + 1 < m && labels[static_cast<std::size_t>(r) * m + c + 1] != l) || (r + 1 < m && labels[static_cast<std::size_t>(r + 1) * m + c] != l);
}

RgbaImage paint(int m, int scale, auto&& colour_of) {
    RgbaImage img;
    img.width = img.height = static_cast<std::uint32_t>(m * scale);
    img.rgba.assign(std::size_t{img.width} * img.height * 4, 1.0f);
    for (int r = 0; r < m; ++r)
        for (int c = 0; c < m; ++c) {
            const std::array<float, 3> rgb = colour_of(r, c);
            for (int y = r * scale; y < (r + 1) * scale; ++y)
                for (int x = c * scale; x < (c + 1) * scale; ++x)
                    for (int k = 0; k < 3; ++k) img.rgba[(static_cast<std::size_t>(y) * img.width + x) * 4 + k] = rgb[k];
        }
    return img;
}

}  // namespace

RgbaImage u_matrix_image(const std::vector<float>& u, const std::vector<int>& labels, int m, int scale) {
    // Scaled between the 1st and 99th percentiles: a few dead neurons' ridges would
    // otherwise leave the rest of the map in one colour.
    std::vector<float> sorted(u);
    std::sort(sorted.begin(), sorted.end());
    const double lo = sorted[sorted.size() / 100], hi = sorted[sorted.size() - 1 - sorted.size() / 100];
    const double span = hi > lo ? hi - lo : 1.0;
    return paint(m, scale, [&](int r, int c) {
        if (!labels.empty() && on_boundary(labels, m, r, c)) return std::array<float, 3>{0.1f, 0.1f, 0.1f};
        return hot_to_cold((u[static_cast<std::size_t>(r) * m + c] - lo) / span);
    });
}

RgbaImage som_cluster_image(const std::vector<int>& labels, const std::vector<ClusterStyle>& styles, int m, int scale) {
    return paint(m, scale, [&](int r, int c) {
        const int l = labels[static_cast<std::size_t>(r) * m + c];
        if (l < 0 || static_cast<std::size_t>(l) >= styles.size()) return std::array<float, 3>{0, 0, 0};
        if (on_boundary(labels, m, r, c)) return std::array<float, 3>{0.1f, 0.1f, 0.1f};
        return styles[l].rgb;
    });
}

}  // namespace vistf
