#pragma once
// The form each tool renders of a TF (tf_export.hpp): the file it reads, and the opacity it
// shows at any intensity x and gradient magnitude |grad| (data units per mm), per vistf's
// reference length, so that vistf can measure what the form shows.
#include <functional>
#include <optional>
#include <vector>

#include "compute/interop/separable_fit.hpp"
#include "compute/interop/tf_export.hpp"
#include "engine/tf/interop/foreign_tf.hpp"
#include "engine/volume/volume.hpp"

namespace vistf {

/// A TF's bins in absolute units: intensity over its domain, gradient over [0, its maximum].
struct TfGrid {
    double x0 = 0, x1 = 1, gmax = 1;
    std::uint32_t ni = 1, ng = 1;
    double x(std::uint32_t i) const { return x0 + (i + 0.5) * (x1 - x0) / ni; }
    double gm(std::uint32_t g) const { return (g + 0.5) * gmax / ng; }
    std::uint32_t bin_x(double v) const;
    std::uint32_t bin_g(double v) const;
    std::size_t bin(double v, double gm_value) const { return bin_x(v) + std::size_t{ni} * bin_g(gm_value); }
};

using ShownOpacity = std::function<double(double x, double gm)>;

/// What every form is made from: the TF (domains pinned, gradient per mm), its grid, its
/// opacity with the voxels per bin, its colour per intensity bin, and the volume's lengths.
struct FormInputs {
    const TransferFunction& tf;
    TfGrid grid;
    OpacityTable table;
    std::vector<std::array<double, 3>> colour;
    ValueRange data;
    double reference_mm = 1;  ///< vistf's reference length: the smallest spacing
    double mean_spacing_mm = 1;
    double unit_mm = 1;       ///< the length the TF's opacities are for
    std::optional<ImportedFunctions> imported;
    const TfExportParams& params;
};

struct ExportForm {
    std::vector<ExportedFile> files;  ///< empty unless asked for
    ShownOpacity shown;
    std::optional<double> niivue_exponent;
    bool exact = false;  ///< an unedited import's own functions
};

/// `with_files`: also write the files' text (only the chosen format's are needed).
ExportForm export_form(TfExportFormat format, const FormInputs& in, bool with_files);

/// The TF itself, as vistf shows it.
ShownOpacity shown_original(const FormInputs& in);

}  // namespace vistf
