#include "compute/rules/interval_baseline.hpp"

#include <algorithm>

#include "compute/rules/refinement.hpp"

namespace vistf {

IntervalBaseline interval_baseline(const std::vector<float>& values, const std::array<std::size_t, 3>& dims, const SliceLabels& labels,
                                   const std::vector<std::uint8_t>& background) {
    constexpr int kBins = 128;
    const auto [lo_it, hi_it] = std::minmax_element(values.begin(), values.end());
    const double lo = *lo_it, span = std::max(static_cast<double>(*hi_it) - lo, 1e-30);
    auto bin = [&](float v) { return std::min(kBins - 1, static_cast<int>((v - lo) / span * kBins)); };
    // Per bin, target and non-target counts on the labelled slices; prefix sums give any interval.
    std::vector<double> t(kBins + 1, 0), o(kBins + 1, 0);
    for (const auto i : slice_voxels(dims, labels.axis, labels.slices)) {
        if (labels.target[i]) t[bin(values[i]) + 1] += 1;
        else if (background.empty() || !background[i]) o[bin(values[i]) + 1] += 1;
    }
    for (int b = 0; b < kBins; ++b) {
        t[b + 1] += t[b];
        o[b + 1] += o[b];
    }
    IntervalBaseline r;
    int best_a = 0, best_b = kBins;
    for (int a = 0; a < kBins; ++a)
        for (int b = a + 1; b <= kBins; ++b) {
            const double tp = t[b] - t[a], fp = o[b] - o[a];
            const double dice = 2 * tp / (tp + fp + t[kBins]);
            if (dice > r.labelled_dice) {
                r.labelled_dice = dice;
                best_a = a;
                best_b = b;
            }
        }
    r.lo = lo + span * best_a / kBins;
    r.hi = lo + span * best_b / kBins;
    std::vector<std::uint8_t> mask(values.size()), seeds(values.size(), 0);
    for (std::size_t i = 0; i < values.size(); ++i) {
        const int b = bin(values[i]);
        mask[i] = b >= best_a && b < best_b && (background.empty() || !background[i]);
    }
    for (const auto i : slice_voxels(dims, labels.axis, labels.slices)) seeds[i] = labels.target[i];
    r.target = pick_component(mask, dims, seeds);
    return r;
}

}  // namespace vistf
