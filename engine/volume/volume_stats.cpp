#include "engine/volume/volume_stats.hpp"

#include <algorithm>
#include <cmath>

namespace vistf {

VolumeStats compute_stats(const Volume& v, std::size_t bins) {
    VolumeStats s;
    s.range = value_range(v);
    constexpr std::size_t fine_bins = 4096;
    std::vector<std::uint64_t> fine(fine_bins, 0);
    const double span = s.range.max - s.range.min;
    const double scale = span > 0 ? fine_bins / span : 0;
    double sum = 0, sum2 = 0;
    std::size_t finite = 0;
    visit_voxels(v, [&](const auto* p, std::size_t n) {
        for (std::size_t i = 0; i < n; ++i) {
            const double x = static_cast<double>(p[i]);
            if (!std::isfinite(x)) continue;  // no data (no_data.hpp)
            ++finite;
            sum += x;
            sum2 += x * x;
            fine[std::min(fine_bins - 1, static_cast<std::size_t>((x - s.range.min) * scale))]++;
            s.at_minimum += x == s.range.min;
        }
    });
    const double n = static_cast<double>(finite);
    if (n == 0) return s;
    s.mean = sum / n;
    s.stddev = std::sqrt(std::max(0.0, sum2 / n - s.mean * s.mean));
    for (std::size_t k = 0; k < percentile_levels.size(); ++k) {
        const double target = percentile_levels[k] / 100.0 * n;
        double acc = 0;
        std::size_t b = 0;
        for (; b < fine_bins; ++b) {
            acc += static_cast<double>(fine[b]);
            if (acc >= target) break;
        }
        s.percentiles[k] = span > 0 ? s.range.min + (static_cast<double>(std::min(b, fine_bins - 1)) + 0.5) / scale : s.range.min;
        if (v.type == ScalarType::u8 || (!is_float(v.type) && span < fine_bins)) s.percentiles[k] = std::floor(s.percentiles[k]);
    }
    s.histogram.assign(bins, 0);
    for (std::size_t b = 0; b < fine_bins; ++b) s.histogram[b * bins / fine_bins] += fine[b];
    return s;
}

std::size_t otsu_split(const std::vector<double>& counts) {
    double total = 0, sum = 0;
    for (std::size_t b = 0; b < counts.size(); ++b) {
        total += counts[b];
        sum += static_cast<double>(b) * counts[b];
    }
    double w0 = 0, sum0 = 0, best = -1;
    std::size_t best_bin = 0;
    for (std::size_t b = 0; b + 1 < counts.size(); ++b) {
        w0 += counts[b];
        sum0 += static_cast<double>(b) * counts[b];
        const double w1 = total - w0;
        if (w0 == 0 || w1 == 0) continue;
        const double m0 = sum0 / w0, m1 = (sum - sum0) / w1;
        const double between = w0 * w1 * (m0 - m1) * (m0 - m1);
        if (between > best) {
            best = between;
            best_bin = b;
        }
    }
    return best_bin;
}

Foreground foreground_percentiles(const Volume& v, const std::vector<double>& levels) { return foreground_percentiles(v, levels, value_range(v)); }

Foreground foreground_percentiles(const Volume& v, const std::vector<double>& levels, const ValueRange& range) {
    Foreground f;
    constexpr std::size_t fine_bins = 4096, coarse_bins = 256;
    const double span = range.max - range.min;
    const double scale = span > 0 ? fine_bins / span : 0;
    std::vector<double> fine(fine_bins, 0);
    visit_voxels(v, [&](const auto* p, std::size_t n) {
        for (std::size_t i = 0; i < n; ++i) {
            const double x = static_cast<double>(p[i]);
            if (std::isfinite(x)) fine[std::min(fine_bins - 1, static_cast<std::size_t>((x - range.min) * scale))] += 1;
        }
    });
    std::vector<double> coarse(coarse_bins, 0);
    for (std::size_t b = 0; b < fine_bins; ++b) coarse[b * coarse_bins / fine_bins] += fine[b];
    const std::size_t split = otsu_split(coarse);  // the last background bin
    const std::size_t first = (split + 1) * (fine_bins / coarse_bins);
    f.threshold = range.min + static_cast<double>(first) / (scale > 0 ? scale : 1);
    double n = 0;
    for (std::size_t b = first; b < fine_bins; ++b) n += fine[b];
    f.voxels = static_cast<std::size_t>(n);
    for (const double level : levels) {
        const double target = level / 100.0 * n;
        double acc = 0;
        std::size_t b = first;
        for (; b + 1 < fine_bins; ++b) {
            acc += fine[b];
            if (acc >= target) break;
        }
        f.percentiles.push_back(span > 0 ? range.min + (static_cast<double>(b) + 0.5) / scale : range.min);
    }
    return f;
}

}  // namespace vistf
