#include "compute/autotf/diagnostics.hpp"

#include <algorithm>
#include <cmath>

#include "engine/render/plot.hpp"

namespace vistf {

namespace {

RgbaImage segmented_histogram(const IgmHistogram& h, const ColorTf& colors) {
    const int w = h.intensity_bins, ht = h.gradient_bins, scale = 2;
    double top = 0;
    for (double c : h.counts) top = std::max(top, std::log1p(c));
    RgbaImage img;
    img.width = static_cast<std::uint32_t>(w * scale);
    img.height = static_cast<std::uint32_t>(ht * scale);
    img.rgba.assign(4 * std::size_t{img.width} * img.height, 1.0f);
    const auto& labels = colors.segmentation.labels;
    for (int y = 0; y < ht; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * w + x;
            const float grey = top > 0 ? static_cast<float>(1.0 - std::log1p(h.counts[i]) / top) : 1.0f;
            std::array<float, 3> c{grey, grey, grey};
            const int l = labels[i];
            // A boundary between two segments (not the fringe against empty bins).
            auto other = [&](std::size_t j) { return labels[j] >= 0 && labels[j] != l; };
            const bool edge = l >= 0 && ((x + 1 < w && other(i + 1)) || (y + 1 < ht && other(i + static_cast<std::size_t>(w))));
            if (edge)
                for (int k = 0; k < 3; ++k) c[k] = static_cast<float>(colors.rgb[static_cast<std::size_t>(l)][k] * 0.8);
            // Gradient magnitude upwards: image row 0 is the top gradient bin.
            for (int dy = 0; dy < scale; ++dy)
                for (int dx = 0; dx < scale; ++dx) {
                    float* px = &img.rgba[4 * ((static_cast<std::size_t>(ht - 1 - y) * scale + dy) * img.width + static_cast<std::size_t>(x) * scale + dx)];
                    px[0] = c[0];
                    px[1] = c[1];
                    px[2] = c[2];
                }
        }
    for (const auto& cen : colors.centroids)  // a dark cross on each centroid
        for (int d = -4; d <= 4; ++d)
            for (const auto& [dx, dy] : {std::pair{d, 0}, std::pair{0, d}}) {
                const int x = static_cast<int>(cen[0] * scale) + dx, y = static_cast<int>((ht - cen[1]) * scale) + dy;
                if (x < 0 || y < 0 || x >= static_cast<int>(img.width) || y >= static_cast<int>(img.height)) continue;
                float* px = &img.rgba[4 * (static_cast<std::size_t>(y) * img.width + static_cast<std::size_t>(x))];
                px[0] = 0.8f;
                px[1] = 0.0f;
                px[2] = 0.0f;
            }
    return img;
}

}  // namespace

std::vector<double> intensity_marginal(const std::vector<double>& p, std::size_t intensity_bins) {
    std::vector<double> m(intensity_bins, 0.0);
    for (std::size_t b = 0; b < p.size(); ++b) m[b % intensity_bins] += p[b];
    return m;
}

AutoTfDiagnostics auto_tf_diagnostics(const AutoTfResult& r) {
    AutoTfDiagnostics d;
    d.histogram = segmented_histogram(r.histograms.colour, r.colors);
    if (!r.newton) return d;
    // Target (black), observed before (blue) and after (red).
    d.visibility = line_plot({{intensity_marginal(r.q), {0, 0, 0}},
                              {intensity_marginal(r.newton->initial_visibility.distribution()), {0.2f, 0.35f, 0.9f}},
                              {intensity_marginal(r.newton->final_visibility.distribution()), {0.85f, 0.15f, 0.1f}}},
                             512, 256);
    double jmax = 0;
    for (double v : r.newton->js_divergence) jmax = std::max(jmax, v);
    d.convergence = line_plot({{r.newton->js_divergence, {0.85f, 0.15f, 0.1f}}}, 400, 200, 0.0, std::max(jmax, 1e-6));
    return d;
}

}  // namespace vistf
