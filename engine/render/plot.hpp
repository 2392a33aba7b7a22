#pragma once
// Small raster plots for diagnostic images (convergence curves, distributions): white
// background, light grid, one colour per series, no text. Enough to see a trend at a glance.
#include <array>
#include <vector>

#include "engine/render/render_inputs.hpp"

namespace vistf {

struct PlotSeries {
    std::vector<double> y;         ///< evenly spaced in x
    std::array<float, 3> rgb{0, 0, 0};
};

/// Line plot of all series on shared axes: x over each series' index range, y over
/// [y_min, y_max] (auto from the data when y_min == y_max).
RgbaImage line_plot(const std::vector<PlotSeries>& series, std::uint32_t width, std::uint32_t height, double y_min = 0, double y_max = 0);

}  // namespace vistf
