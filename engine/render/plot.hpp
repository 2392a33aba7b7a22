#pragma once
// Small raster plots for diagnostic images (convergence curves, distributions): white
// background, light grid, one colour per series, and, when a font is found (text.hpp), tick
// values on both axes, the axes' names, a title and a legend of the named series.
#include <array>
#include <string>
#include <vector>

#include "engine/render/render_inputs.hpp"

namespace vistf {

struct PlotSeries {
    std::vector<double> y;         ///< evenly spaced in x
    std::array<float, 3> rgb{0, 0, 0};
    std::string name;              ///< in the legend; empty: not listed
};

struct PlotLabels {
    std::string title, x, y;       ///< the plot's and its axes' names
    /// The x values of a series' first and last samples, for the x ticks; equal: the sample
    /// index (0 .. n - 1 of the longest series).
    double x_first = 0, x_last = 0;
};

/// Where the x axis gets its ticks: whole numbers when both ends are (epochs, generations,
/// iterations: never 2.25), at most five; otherwise the ends and three between.
std::vector<double> x_ticks(double first, double last);

/// Line plot of all series on shared axes: x over each series' index range, y over
/// [y_min, y_max] (auto from the data when y_min == y_max). Values beyond y_max are drawn
/// at the top edge (a clipped scale).
RgbaImage line_plot(const std::vector<PlotSeries>& series, std::uint32_t width, std::uint32_t height, double y_min = 0, double y_max = 0,
                    const PlotLabels& labels = {});

}  // namespace vistf
