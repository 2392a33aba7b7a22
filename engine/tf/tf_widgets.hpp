#pragma once
// 2-D transfer functions drawn as widgets over the IGM histogram (the viewer's editor):
// rectangles and Gaussians in normalised intensity x gradient-magnitude space, each with a
// colour and a peak opacity. They are rasterised into the bins a TransferFunction holds,
// and kept beside them in the TF file ("widgets") so that the editor can open them again.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/tf/transfer_function.hpp"

namespace vistf {

struct TfWidget {
    enum class Shape { rectangle, gaussian };
    Shape shape = Shape::rectangle;
    /// Normalised (intensity, gradient magnitude), each in [0, 1] over the TF's domain.
    std::array<double, 2> centre{0.5, 0.5};
    /// Rectangle: half its width and height; Gaussian: sigma along each axis. Positive.
    std::array<double, 2> half_size{0.1, 0.5};
    std::array<float, 4> rgba{1, 1, 1, 0.5};  ///< colour, and the opacity at the centre
};

/// The widget's opacity at normalised (x, y): rgba[3] inside a rectangle (0 outside), or
/// rgba[3] exp(-(dx^2 / sx^2 + dy^2 / sy^2) / 2) for a Gaussian.
double widget_opacity(const TfWidget& w, double x, double y);

/// Bins of `intensity_bins` x `gradient_bins` (1: a 1-D TF over intensity, at y = 0.5). At
/// each bin centre the widgets combine as layers of independent absorption: opacity
/// 1 - prod(1 - a_k), colour the opacity-weighted mean of theirs. The TF keeps the widgets.
TransferFunction from_widgets(const std::vector<TfWidget>& widgets, std::uint32_t intensity_bins = 256, std::uint32_t gradient_bins = 64);

nlohmann::json widgets_to_json(const std::vector<TfWidget>& widgets);
/// Throws UsageError naming `name` and the widget for a wrong shape, centre outside [0, 1],
/// a size that is not positive, or RGBA outside [0, 1].
std::vector<TfWidget> parse_widgets(const nlohmann::json& j, const std::string& name);

}  // namespace vistf
