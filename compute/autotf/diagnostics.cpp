#include "compute/autotf/diagnostics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/render/plot.hpp"
#include "engine/render/text.hpp"

namespace vistf {

// Each bin tinted by its colour segment: pale where few voxels fall, strong where many.
RgbaImage histogram_picture(const IgmHistogram& h, const ColorTf* colors, int scale) {
    const int w = h.intensity_bins, ht = h.gradient_bins;
    scale = std::max(scale, 1);
    const bool text = has_font();
    const int left = text ? 52 : 0, bottom = text ? 34 : 0, top = text ? 22 : 0, right = text ? 10 : 0;
    double peak = 0;
    for (double c : h.counts) peak = std::max(peak, std::log1p(c));
    RgbaImage img;
    img.width = static_cast<std::uint32_t>(w * scale + left + right);
    img.height = static_cast<std::uint32_t>(ht * scale + top + bottom);
    img.rgba.assign(4 * std::size_t{img.width} * img.height, 1.0f);
    static const std::vector<int> none;
    const std::vector<int>& labels = colors && colors->segmentation.labels.size() == h.counts.size() ? colors->segmentation.labels : none;
    const auto label = [&](int x, int y) { return x < 0 || y < 0 || x >= w || y >= ht || labels.empty() ? -1 : labels[static_cast<std::size_t>(y) * w + x]; };
    const auto set = [&](int x, int y, const std::array<float, 3>& c) {  // bin (x, y), gradient upwards
        for (int dy = 0; dy < scale; ++dy)
            for (int dx = 0; dx < scale; ++dx) {
                float* px = &img.rgba[4 * ((static_cast<std::size_t>(top) + static_cast<std::size_t>(ht - 1 - y) * scale + dy) * img.width + static_cast<std::size_t>(left) +
                                           static_cast<std::size_t>(x) * scale + dx)];
                std::copy(c.begin(), c.end(), px);
            }
    };
    for (int y = 0; y < ht; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * w + x;
            const float density = peak > 0 ? static_cast<float>(std::log1p(h.counts[i]) / peak) : 0.0f;
            const int l = label(x, y);
            std::array<float, 3> c{1 - density, 1 - density, 1 - density};
            if (l >= 0 && h.counts[i] > 0) {
                const float t = 0.25f + 0.65f * density;
                for (int k = 0; k < 3; ++k) c[static_cast<std::size_t>(k)] = 1 - t + t * static_cast<float>(colors->rgb[static_cast<std::size_t>(l)][static_cast<std::size_t>(k)]);
            }
            // A boundary between two segments on any side (not the fringe against empty bins).
            const auto other = [&](int lx, int ly) { const int o = label(lx, ly); return o >= 0 && o != l; };
            if (l >= 0 && (other(x + 1, y) || other(x - 1, y) || other(x, y + 1) || other(x, y - 1))) c = {0.12f, 0.12f, 0.12f};
            set(x, y, c);
        }
    for (const auto& cen : colors ? colors->centroids : std::vector<std::array<double, 2>>{})  // a red cross on each centroid
        for (int d = -4; d <= 4; ++d)
            for (const auto& [dx, dy] : {std::pair{d, 0}, std::pair{0, d}}) {
                const int x = left + static_cast<int>(cen[0] * scale) + dx, y = top + static_cast<int>((ht - cen[1]) * scale) + dy;
                if (x < 0 || y < 0 || x >= static_cast<int>(img.width) || y >= static_cast<int>(img.height)) continue;
                float* px = &img.rgba[4 * (static_cast<std::size_t>(y) * img.width + static_cast<std::size_t>(x))];
                px[0] = 0.8f;
                px[1] = 0.0f;
                px[2] = 0.0f;
            }
    if (!text) return img;
    const std::array<float, 3> ink{0.15f, 0.15f, 0.15f};
    const float px = 11;
    char buf[32];
    for (int k = 0; k <= 4; ++k) {
        const int x = left + w * scale * k / 4, y = top + ht * scale - ht * scale * k / 4;
        std::snprintf(buf, sizeof buf, "%.4g", h.intensity_range.min + (h.intensity_range.max - h.intensity_range.min) * k / 4);
        const int tw = text_width(buf, px);
        draw_text(img, std::clamp(x - tw / 2, 0, static_cast<int>(img.width) - tw), top + ht * scale + 3, buf, px, ink);
        std::snprintf(buf, sizeof buf, "%.3g", h.gradient_max * k / 4);
        draw_text(img, left - 4 - text_width(buf, px), std::clamp(y - 7, 0, static_cast<int>(img.height) - 12), buf, px, ink);
    }
    const char* xl = "intensity";
    draw_text(img, left + (w * scale - text_width(xl, px)) / 2, top + ht * scale + 18, xl, px, ink);
    draw_text(img, left + 4, 3, "gradient magnitude (upwards)", px, ink);
    return img;
}

std::vector<double> intensity_marginal(const std::vector<double>& p, std::size_t intensity_bins) {
    std::vector<double> m(intensity_bins, 0.0);
    for (std::size_t b = 0; b < p.size(); ++b) m[b % intensity_bins] += p[b];
    return m;
}

std::vector<std::pair<std::string, RgbaImage>> auto_tf_pictures(const AutoTfResult& result) {
    AutoTfDiagnostics d = auto_tf_diagnostics(result);
    std::vector<std::pair<std::string, RgbaImage>> out{{"_histogram.png", std::move(d.histogram)}};
    if (d.visibility) out.emplace_back("_visibility.png", std::move(*d.visibility));
    if (d.convergence) out.emplace_back("_convergence.png", std::move(*d.convergence));
    return out;
}

AutoTfDiagnostics auto_tf_diagnostics(const AutoTfResult& r) {
    AutoTfDiagnostics d;
    d.histogram = histogram_picture(r.histograms.colour, &r.colors);
    if (!r.newton) return d;
    // Target (black), observed before (blue) and after (red: the TF shown, after the level).
    // The scale is clipped above the target and the result, so that the "before" spike does
    // not flatten them.
    const VisibilityBins& shown = r.level ? r.level->visibility : r.newton->final_visibility;
    const std::vector<double> target = intensity_marginal(r.q), before = intensity_marginal(r.newton->initial_visibility.distribution()),
                              after = intensity_marginal(shown.distribution());
    double top = 0;
    for (const auto* s : {&target, &after})
        for (double v : *s) top = std::max(top, v);
    PlotLabels vis{"visibility by intensity (clipped at 1.3 x target and after)", "intensity bin", "visibility", 0, static_cast<double>(target.size() - 1)};
    d.visibility = line_plot({{target, {0, 0, 0}, "target"}, {before, {0.2f, 0.35f, 0.9f}, "before"}, {after, {0.85f, 0.15f, 0.1f}, "after"}}, 560, 300, 0.0,
                             std::max(1.3 * top, 1e-9), vis);
    double jmax = 0;
    for (double v : r.newton->js_divergence) jmax = std::max(jmax, v);
    PlotLabels conv{"convergence", "Newton evaluation", "D_JS"};
    d.convergence = line_plot({{r.newton->js_divergence, {0.85f, 0.15f, 0.1f}, "D_JS"}}, 440, 240, 0.0, std::max(jmax, 1e-6), conv);
    return d;
}

}  // namespace vistf
