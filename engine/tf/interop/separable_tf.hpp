#pragma once
// The transfer function of 3D Slicer, ParaView and VTK's 1-D + gradient-opacity mapper:
// colour(x) and scalar opacity(x) over intensity, times gradient opacity(|grad|), each a
// piecewise function of points in the data's own units. The .vp, .vp.json, presets.xml,
// ParaView and niivue readers (slicer_files.hpp, paraview_preset.hpp, niivue_colormap.hpp)
// all produce one, and the exporter (compute/interop/tf_export.hpp) writes one.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/tf/transfer_function.hpp"

namespace vistf {

/// A point of vtkPiecewiseFunction: y at x, and the shape of the segment to the next point
/// (midpoint 0.5 and sharpness 0: linear).
struct FunctionPoint {
    double x = 0, y = 0, midpoint = 0.5, sharpness = 0;
};
/// A point of vtkColorTransferFunction (RGB in 0..1).
struct ColorPoint {
    double x = 0;
    std::array<double, 3> rgb{};
    double midpoint = 0.5, sharpness = 0;
};

struct SeparableTf {
    std::string name;
    std::vector<FunctionPoint> scalar_opacity;    ///< opacity over intensity
    /// Over |grad| in data units per mean voxel spacing: VTK 9.1's GPU ray caster divides its
    /// central difference by 2 x spacing / mean spacing (measured: tests/interop). Empty: 1.
    std::vector<FunctionPoint> gradient_opacity;
    std::vector<ColorPoint> color;
    /// VTK's scalarOpacityUnitDistance; nullopt: vistf's reference length (niivue's opacities,
    /// which are per sample of its own step, carry no length).
    std::optional<double> opacity_unit_mm = 1.0;
    // Shading as the tools store it (vistf shades by its own model; kept for the round trip).
    int interpolation = 1;  ///< 0 nearest, 1 linear
    bool shade = false;
    double ambient = 0.1, diffuse = 0.7, specular = 0.2, specular_power = 10;
    std::vector<double> effective_range;  ///< Slicer's [lo, hi] when the file has one
};

/// Throws InputError naming `where` and the function when a point is not finite or beyond
/// +-1e12, x goes down, an opacity or colour is outside [0, 1], a shading value is outside its range, or
/// the colour (or, with `need_opacity`, the scalar opacity) has no point.
void validate(const SeparableTf& s, const std::string& where, bool need_opacity = true);

/// vtkPiecewiseFunction's value at x: constant outside the points, the segment's curve
/// between them. Points must be sorted by x (the readers check).
double evaluate(const std::vector<FunctionPoint>& points, double x);
std::array<double, 3> evaluate(const std::vector<ColorPoint>& points, double x);

/// Opacity for a sample of length l mm at opacity a per u mm: 1 - (1 - a)^(l / u).
double opacity_for_length(double a, double from_mm, double to_mm);
/// `s` with its scalar opacity given per `mm` instead (the same picture).
SeparableTf with_opacity_unit(SeparableTf s, double mm);

/// The TF vistf renders: scalar x gradient opacity and colour sampled at bin centres, over
/// the points' own span (absolute units, never rescaled to a volume), opacity per
/// `opacity_unit_mm`, gradient per mean voxel spacing (gradient_in_mm converts it once the
/// volume is known). 1-D when the gradient opacity is constant (then folded into the
/// scalar one). Bins: at least 256, enough for 4 per narrowest segment, at most 4096 per
/// axis and 2^20 in all.
TransferFunction sample_separable(const SeparableTf& s);

/// The functions as JSON (kept in an imported TF's provenance, so that exporting it again
/// writes the same numbers) and back; from_json throws InputError naming `where`.
nlohmann::json to_json(const SeparableTf& s);
SeparableTf separable_from_json(const nlohmann::json& j, const std::string& where);

}  // namespace vistf
