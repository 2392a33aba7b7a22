#pragma once
// A 2-D map of doubles on the stimulus's pixel grid (fixation maps, saliency maps, masks),
// row-major with row 0 at the top, and the few whole-map operations the metrics share.
#include <cstddef>
#include <vector>

namespace vistf::attention {

struct Map {
    int width = 0, height = 0;
    std::vector<double> v;

    Map() = default;
    Map(int w, int h, double fill = 0.0) : width(w), height(h), v(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), fill) {}
    std::size_t size() const { return v.size(); }
    double& at(int x, int y) { return v[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)]; }
    double at(int x, int y) const { return v[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)]; }
    bool same_size(const Map& o) const { return width == o.width && height == o.height; }
};

/// (m - min) / (max - min); a constant map becomes all zeros.
Map min_max_normalized(const Map& m);
double sum(const Map& m);
double mean(const Map& m);
/// Standard deviation with the N - 1 denominator (MATLAB's std).
double sample_std(const Map& m);
/// Bilinear resampling with pixel centres aligned (as MATLAB imresize's coordinate mapping,
/// without its antialiasing): used only when a saliency map is not on the fixation grid.
Map resized_bilinear(const Map& m, int width, int height);

}  // namespace vistf::attention
