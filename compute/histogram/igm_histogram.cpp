#include "compute/histogram/igm_histogram.hpp"

#include <algorithm>
#include <cmath>

#include "engine/render/render_inputs.hpp"

namespace vistf {

IgmHistogram igm_histogram(const Volume& v, int intensity_bins, int gradient_bins, std::optional<double> gradient_max) {
    // The renderer's gradient volume: the same central differences and robust maximum.
    const VolumeRenderData r = prepare_volume(v, gradient_max);
    IgmHistogram h;
    h.intensity_bins = intensity_bins;
    h.gradient_bins = gradient_bins;
    h.intensity_range = r.range;
    h.gradient_max = r.gradient_max;
    h.counts.assign(static_cast<std::size_t>(intensity_bins) * gradient_bins, 0.0);
    const double span = r.range.max - r.range.min;
    visit_voxels(v, [&](const auto* p, std::size_t n) {
        for (std::size_t i = 0; i < n; ++i) {
            const double t = span > 0 ? (static_cast<double>(p[i]) - r.range.min) / span : 0.0;
            const int bi = std::min(intensity_bins - 1, static_cast<int>(t * intensity_bins));
            const int bg = std::min(gradient_bins - 1, static_cast<int>(r.gradient[4 * i + 3] / 255.0 * gradient_bins));
            h.counts[static_cast<std::size_t>(bi + intensity_bins * bg)] += 1;
        }
    });
    return h;
}

io::Map2D log_map(const IgmHistogram& h) {
    io::Map2D m{h.intensity_bins, h.gradient_bins, std::vector<float>(h.counts.size())};
    for (std::size_t i = 0; i < h.counts.size(); ++i) m.values[i] = static_cast<float>(std::log1p(h.counts[i]));
    return m;
}

}  // namespace vistf
