#pragma once
// A transfer function: colour and opacity per bin of intensity (1-D) or of intensity x
// gradient magnitude (2-D, the IGM space). Bins are looked up by nearest bin, so a TF bin
// is exactly what the visibility-driven methods optimise.
//
// Domain: intensity in data units (after rescale), gradient magnitude in data units per
// mm. Either may be "auto": the volume's value range, and the robust maximum (99.9th
// percentile) of its gradient magnitude. What "auto" resolved to is written back when a TF
// is saved with a volume, so a TF means the same thing on reload.
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace vistf {

struct TransferFunction {
    std::uint32_t intensity_bins = 256;
    std::uint32_t gradient_bins = 1;  ///< 1: a 1-D TF
    /// RGBA in [0, 1] per bin, intensity fastest: index = i + intensity_bins * g.
    /// Opacity is per reference length (the smallest voxel spacing), or per opacity_unit_mm.
    std::vector<std::array<float, 4>> rgba;
    std::optional<std::array<double, 2>> intensity_domain;  ///< nullopt: "auto"
    std::optional<double> gradient_max;                     ///< nullopt: "auto"
    /// The length (mm) an opacity is given for; nullopt: the reference length (the smallest
    /// voxel spacing), vistf's own. TFs read from 3D Slicer, ParaView or VTK give 1 mm, their
    /// scalarOpacityUnitDistance (engine/tf/interop/).
    std::optional<double> opacity_unit_mm;
    /// The unit of gradient_max: data units per mm (vistf's), or per the volume's mean voxel
    /// spacing, as VTK 9.1's GPU ray caster (and so 3D Slicer) measures it; a TF read from
    /// their files keeps theirs until it meets its volume (gradient_in_mm).
    enum class GradientUnit { mm, mean_voxel } gradient_unit = GradientUnit::mm;
    nlohmann::json control_points = nullptr;                ///< as given (kept for editing)
    nlohmann::json widgets = nullptr;                       ///< 2-D widgets it was drawn with (tf_widgets.hpp)
    nlohmann::json provenance = nlohmann::json::object();   ///< which method and parameters made it

    bool is_2d() const { return gradient_bins > 1; }
    std::size_t bin_count() const { return std::size_t{intensity_bins} * gradient_bins; }
    const std::array<float, 4>& at(std::uint32_t i, std::uint32_t g) const { return rgba[i + std::size_t{intensity_bins} * g]; }
};

/// `tf` with its gradient axis in data units per mm for a volume of `spacing` (mm): a
/// gradient_max per mean voxel spacing is divided by that spacing. Unchanged when in mm.
TransferFunction gradient_in_mm(TransferFunction tf, const std::array<double, 3>& spacing);

/// The volume the TF was made for, as its provenance names it ("input"), if it does.
std::optional<std::string> provenance_input(const TransferFunction& tf);

/// Reads a TF file (format in README). Throws UsageError (exit 2) naming the file for a
/// wrong shape, values outside [0, 1], or malformed JSON.
TransferFunction load_transfer_function(const std::filesystem::path& path);
TransferFunction parse_transfer_function(const nlohmann::json& j, const std::string& name);
nlohmann::json to_json(const TransferFunction& tf);
/// Writes atomically.
void save_transfer_function(const std::filesystem::path& path, const TransferFunction& tf);

/// An [r, g, b, a] array, each in [0, 1]; throws UsageError naming `where`.
std::array<float, 4> parse_tf_rgba(const nlohmann::json& v, const std::string& where);

/// A 1-D TF from control points at normalised intensities x in [0, 1] (piecewise linear
/// between points, constant outside), sampled at bin centres.
struct ControlPoint {
    double x;
    std::array<float, 4> rgba;
};
TransferFunction from_control_points(std::vector<ControlPoint> points, std::uint32_t bins = 256);

}  // namespace vistf
