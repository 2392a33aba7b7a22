#pragma once
// Transfer-function presets shipped in assets/tf and embedded in the binary.
//
// A preset is fitted to the volume it is used on, because "bone" is not a fixed fraction of
// every scan's value range:
// - CT presets carry control points in Hounsfield units ("hounsfield" block), used when the
//   volume is in HU (a CT modality, or a range with air near -1000); on other CT-like data
//   (8-bit industrial crops, unrescaled scans) their "control_points" in fractions of the
//   value range apply.
// - MR presets name percentiles of the foreground voxels ("foreground_percentiles"): their
//   control points or widgets are fractions of that window, since MR intensities have no
//   physical unit. The foreground is what lies above Otsu's threshold.
#include <optional>
#include <string>
#include <vector>

#include "engine/tf/transfer_function.hpp"
#include "engine/volume/volume.hpp"

namespace vistf {

/// How a preset's positions are read: `automatic` picks by the volume (above);
/// `hounsfield` forces HU, `range` forces fractions of the value range (the files' form).
enum class TfUnits { automatic, hounsfield, range };
/// Parses the --tf-units value (auto, hu, range); throws UsageError naming the option.
TfUnits parse_tf_units(const std::string& s);

std::vector<std::string> preset_names();
/// The preset called `name` ("ct-bone", "mr-brain", ...) in its range form (fractions of the
/// value range), if any.
std::optional<TransferFunction> find_preset(const std::string& name);
/// The preset fitted to `volume` by `units`; its provenance["fit"] says how
/// ({"units": "hounsfield" | "foreground_percentiles" | "range", "reason": ...}).
std::optional<TransferFunction> fit_preset(const std::string& name, const Volume& volume, TfUnits units = TfUnits::automatic);

/// True when the volume's values read as Hounsfield units: a CT modality from DICOM, or a
/// minimum at or below -900 (air) with a maximum at or above 300 (bone).
bool looks_like_hounsfield(const Volume& volume, const ValueRange& range);

/// A --tf argument resolved before any volume is read, so that a bad file or name fails
/// first: a TF file, parsed once (vistf's own, or another tool's: foreign_tf.hpp), or the
/// name of a preset, fitted to the volume later.
struct TfChoice {
    std::string argument;  ///< as given to --tf
    std::optional<TransferFunction> file;
    std::string preset;
    /// The file's TF as it is, or the preset fitted to `volume` (fit_preset).
    TransferFunction for_volume(const Volume& volume, TfUnits units = TfUnits::automatic) const;
};
/// Throws UsageError naming both possibilities when `path_or_name` is neither a TF file nor
/// a preset.
TfChoice choose_tf(const std::string& path_or_name);
/// What a user should hear about how the TF meets `volume` (`volume_name` names it), one
/// sentence each; empty when all is well:
/// - a CT preset fitted to fractions of the range because the data do not read as HU, or an
///   MR preset on data that do, with the presets that suit the volume;
/// - a TF file whose intensity span and the volume's values overlap little (under a quarter
///   of either): a TF made for other data, which vistf never stretches;
/// - --tf-units (`units` other than automatic) given with a TF file, which keeps its own units.
std::vector<std::string> tf_fit_warnings(const TfChoice& choice, const TransferFunction& tf, const Volume& volume, const std::string& volume_name,
                                         TfUnits units = TfUnits::automatic);

/// A TF file as it is, or a preset fitted to `volume` (fit_preset).
TransferFunction load_tf_for(const std::string& path_or_name, const Volume& volume, TfUnits units = TfUnits::automatic);
/// A file path, or a preset name in its range form; throws UsageError naming both.
TransferFunction load_tf_or_preset(const std::string& path_or_name);

}  // namespace vistf
