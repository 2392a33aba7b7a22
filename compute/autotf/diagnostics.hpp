#pragma once
// The images people look at after an automatic TF: the log IGM histogram with the colour
// segments' boundaries and centroids (gradient magnitude upwards), the target and observed
// visibility (intensity marginals) before and after, and the D_JS convergence curve.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "compute/autotf/auto_tf.hpp"
#include "engine/render/render_inputs.hpp"

namespace vistf {

struct AutoTfDiagnostics {
    RgbaImage histogram;
    std::optional<RgbaImage> visibility, convergence;  ///< only when Newton ran
};

AutoTfDiagnostics auto_tf_diagnostics(const AutoTfResult& result);
/// The pictures `vistf auto-tf -o TF.json` writes beside it, each with the suffix that replaces
/// ".json": "_histogram.png", and after Newton "_visibility.png" and "_convergence.png".
std::vector<std::pair<std::string, RgbaImage>> auto_tf_pictures(const AutoTfResult& result);

/// The log IGM histogram as a picture: density dark on white, gradient magnitude upwards,
/// `scale` pixels per bin, axes with the intensity and gradient values when a font is found.
/// With `colors` (of the same grid), each bin is tinted by its segment, the segments'
/// boundaries are closed and dark, and a cross marks each centroid. `vistf igm-histogram
/// --png` and auto-tf's `_histogram.png` are both this picture.
RgbaImage histogram_picture(const IgmHistogram& h, const ColorTf* colors = nullptr, int scale = 2);

/// Sum over gradient bins of a distribution over intensity x gradient bins (intensity fastest).
std::vector<double> intensity_marginal(const std::vector<double>& p, std::size_t intensity_bins = kAutoTfIntensityBins);

}  // namespace vistf
