#pragma once
// A vistf TF written for another tool, with what the conversion loses, as one call for
// every front end (CLI `vistf tf export`, the viewer's Export...).
//
//   slicer-vp, slicer-json  3D Slicer (.vp, .vp.json): separable s(x) t(|grad|), colour(x)
//   paraview                ParaView colour-map/opacity preset: 1-D, colour and opacity(x)
//   vtk                     the 2-D table as a float RGBA .vti for SetTransferFunction2D,
//                           with a Python script beside it that applies it
//   niivue                  colormap JSON of the 1-D form and the setGradientOpacity exponent
//
// The loss is measured on the volume the TF is for: the relative L2 error of the opacity
// over the TF's bins that voxels fall in, and the D_JS of the visibility of the TF as the
// tool renders it (vistf renders that form) to the target: the auto-TF's own target when
// the TF is one, otherwise the visibility of the TF itself.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "compute/visibility/visibility.hpp"
#include "engine/render/device_volume.hpp"
#include "engine/tf/interop/separable_tf.hpp"
#include "engine/tf/transfer_function.hpp"
#include "engine/util/progress.hpp"

namespace vistf {

enum class TfExportFormat { slicer_vp, slicer_json, paraview, vtk, niivue };
inline constexpr TfExportFormat kTfExportFormats[] = {TfExportFormat::slicer_vp, TfExportFormat::slicer_json, TfExportFormat::paraview,
                                                      TfExportFormat::vtk, TfExportFormat::niivue};
/// "slicer-vp", "slicer-json", "paraview", "vtk", "niivue".
const char* name_of(TfExportFormat f);
/// Every format's name, comma-separated, for messages and help.
std::string export_format_names();
std::optional<TfExportFormat> parse_tf_export_format(const std::string& name);
/// The extension its file takes: ".vp", ".vp.json", ".json" (ParaView, niivue), ".vti".
const char* file_extension_of(TfExportFormat f);
/// The suffix of the script written beside the file ("_apply.py" for vtk, "_apply.js" for
/// niivue), or nullptr.
const char* script_suffix_of(TfExportFormat f);
/// The form the tool renders ("separable", "1-D", "2-D table", "1-D x gradient^gamma").
const char* form_of(TfExportFormat f);

struct TfExportParams {
    TfExportFormat format = TfExportFormat::vtk;
    std::string name = "vistf";  ///< the preset's name inside the file
    VisibilityParams visibility;  ///< how the loss's visibility is observed
    /// False: an auto-TF is observed from the views it was designed with (its provenance).
    bool views_given = false;
    std::uint32_t vtk_width = 256, vtk_height = 256;  ///< the .vti table's texels
    /// The main file's name (no folder), which the VTK script beside it opens.
    std::string file_name = "vistf_tf.vti";
};
/// Throws InvalidParameter naming the first parameter out of range.
void validate(const TfExportParams& params);

struct TfExportLoss {
    TfExportFormat format{};
    double opacity_l2 = 0;     ///< relative L2 error of the opacity over the occupied bins
    double js_divergence = 0;  ///< of the visibility of what the tool shows, to the target
    /// D_JS of the visibility of what the tool shows to that of the TF itself: 0 when the
    /// form shows exactly what the TF shows (the fidelity keeps_most ranks by).
    double js_to_original = 0;
};

struct ExportedFile {
    std::string suffix;  ///< "" for the file named, else what replaces its extension ("_apply.py")
    std::string text;
};

struct TfExportResult {
    TfExportFormat format{};
    std::vector<ExportedFile> files;
    std::vector<TfExportLoss> formats;   ///< every format, in kTfExportFormats order
    TfExportFormat keeps_most{};         ///< the format of lowest js_to_original
    double js_divergence_original = 0;   ///< the TF itself, to the target
    std::string target;                  ///< what D_JS is measured against, in words
    std::optional<double> niivue_gradient_exponent;  ///< for nv.setGradientOpacity
    double niivue_gradient_max = 0;  ///< the |grad| (per mm) the exponent's ratio is taken to
    /// True when the TF is an unedited import whose own functions were written as they were.
    bool exact_functions = false;
    std::uint64_t occupied_bins = 0;     ///< of the TF's bins, those voxels fall in
    /// The loss of `format` (one of `formats`).
    const TfExportLoss& loss() const;
    /// The fraction of voxels whose gradient is above the top of VTK's 2-D axis (0.25 x the
    /// data range per mean voxel spacing), which VTK clamps into its top row.
    double vtk_gradient_clamped = 0;
};

/// `volume` is the volume the TF is for (its range, spacing and gradient magnitude give the
/// axes and weights). Reports "histogram", "fit" and "visibility"; cancellation between them.
TfExportResult export_tf(const DeviceVolume& volume, const TransferFunction& tf, const TfExportParams& params,
                         const Progress& progress = Progress::none());

/// The volume a TF is for when the caller names none: the file its provenance names (`tf`
/// null: a preset, which names none). Throws OptionError asking for {volume} when there is
/// none, or when that file is not there (a relative name is read from this folder).
std::string provenance_volume(const TransferFunction* tf);

/// The parameters for writing `out`: its file name (which the VTK script opens) and the
/// preset's name inside the file (out's name without extensions).
TfExportParams export_params_for(const std::filesystem::path& out, TfExportFormat format);

/// The result as a report: the chosen format's loss, every format's, the target.
nlohmann::json to_json(const TfExportResult& result);

/// Where a file of the result goes when the main one is `out` (its suffix replaces the
/// extension: x.vti -> x_apply.py).
std::filesystem::path exported_path(const std::filesystem::path& out, const ExportedFile& file);
/// Writes every file, each aside first and then moved in place, so that a failure to write
/// leaves the old files as they were.
void write_exported_files(const TfExportResult& result, const std::filesystem::path& out);

}  // namespace vistf
