#include "compute/preprocess/background.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/util/errors.hpp"
#include "engine/volume/no_data.hpp"
#include "engine/volume/volume_stats.hpp"

namespace vistf {

double otsu_threshold(const std::vector<float>& values, double lo, double hi, int bins) {
    if (!(hi > lo)) return hi;
    std::vector<double> count(static_cast<std::size_t>(bins), 0.0);
    const double scale = bins / (hi - lo);
    for (const float v : values) count[static_cast<std::size_t>(std::clamp(static_cast<int>((v - lo) * scale), 0, bins - 1))] += 1;
    return lo + static_cast<double>(otsu_split(count) + 1) / scale;
}

std::vector<float> voxel_values(const Volume& v) { return filled_values(v, no_data_mask(v)); }

void validate(const BackgroundParams& params) {
    // Python's keyword is background_removal=False, the CLI's --no-background-removal: the
    // words name the threshold only, which both spell alike.
    if (params.threshold && !params.enabled) throw OptionError("give {background-threshold} or {no-background-removal|background_removal=False}, not both");
    if (params.threshold && !std::isfinite(*params.threshold)) throw InvalidParameter("background-threshold", *params.threshold, "finite numbers");
}

Background remove_background(const Volume& v, const std::vector<float>& values, const BackgroundParams& params) {
    // With removal off a threshold is ignored, not refused: a rule template edited by hand may hold both.
    if (params.enabled) validate(params);
    Background bg;
    const std::size_t n = v.voxel_count();
    // Voxels without data are background whatever the rule, and seed the region growing as
    // the border does: a NaN field around a brain is outside it.
    bg.mask = no_data_mask(v);
    if (bg.mask.empty()) bg.mask.assign(n, 0);
    std::vector<std::size_t> queue;
    for (std::size_t i = 0; i < n; ++i)
        if (bg.mask[i]) queue.push_back(i);
    if (queue.size() == n) throw InputError(v.source + ": no voxel holds data (all NaN or infinite)");
    if (!params.enabled) {
        bg.rule = "none";
        bg.threshold = -std::numeric_limits<double>::infinity();
        bg.background_voxels = queue.size();
        bg.foreground_voxels = n - queue.size();
        return bg;
    }
    if (params.threshold) {
        bg.threshold = *params.threshold;
        bg.rule = "given";
    } else {
        std::vector<float> with_data;
        if (queue.empty()) with_data = values;
        else
            for (std::size_t i = 0; i < n; ++i)
                if (!bg.mask[i]) with_data.push_back(values[i]);
        const auto [lo, hi] = std::minmax_element(with_data.begin(), with_data.end());
        bg.threshold = otsu_threshold(with_data, *lo, *hi);
        bg.rule = "otsu";
    }
    const auto t = static_cast<float>(bg.threshold);
    const std::size_t nx = v.dims[0], ny = v.dims[1], nz = v.dims[2];
    auto visit = [&](std::size_t i) {
        if (!bg.mask[i] && values[i] < t) {
            bg.mask[i] = 1;
            queue.push_back(i);
        }
    };
    for (std::size_t z = 0; z < nz; ++z)
        for (std::size_t y = 0; y < ny; ++y)
            for (std::size_t x = 0; x < nx; ++x)
                if (x == 0 || y == 0 || z == 0 || x + 1 == nx || y + 1 == ny || z + 1 == nz) visit(v.index(x, y, z));
    // Breadth-first over the 6 neighbours; the queue is consumed from the front by an index.
    for (std::size_t head = 0; head < queue.size(); ++head) {
        const std::size_t i = queue[head];
        const std::size_t x = i % nx, y = (i / nx) % ny, z = i / (nx * ny);
        if (x > 0) visit(i - 1);
        if (x + 1 < nx) visit(i + 1);
        if (y > 0) visit(i - nx);
        if (y + 1 < ny) visit(i + nx);
        if (z > 0) visit(i - nx * ny);
        if (z + 1 < nz) visit(i + nx * ny);
    }
    bg.background_voxels = queue.size();
    bg.foreground_voxels = n - queue.size();
    if (bg.foreground_voxels == 0)
        throw OptionInputError(literal_in_option_words(v.source) + ": every voxel is background (below " + std::to_string(bg.threshold) +
                               " and connected to the border); give a lower {background-threshold} or {no-background-removal|background_removal=False}");
    return bg;
}

}  // namespace vistf
