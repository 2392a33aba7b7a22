#pragma once
// niivue's colormaps (packages/niivue/src/cmaps/*.json, nv.addColormap): R, G, B, A in
// 0..255 at indices I of a 256-entry table that makeLut fills by linear interpolation, I
// ascending from 0 to 255, over the window min..max (data units). Gradient dependence is one
// exponent (nv.setGradientOpacity), not part of the colormap.
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/tf/interop/separable_tf.hpp"

namespace vistf {

struct NiivueColormap {
    std::vector<int> r, g, b, a, index;  ///< one entry per anchor; index is I
    std::optional<double> min, max;
};

/// Throws InputError naming the file and the field: arrays of equal length (at least 2),
/// integers in 0..255, I ascending from 0 to 255 (makeLut's rules).
NiivueColormap parse_niivue_colormap(std::string_view text, const std::string& file);
/// The same from the file's JSON, already parsed.
NiivueColormap niivue_colormap_from(const nlohmann::json& j, const std::string& file);
std::string write_niivue_colormap(const NiivueColormap& c);
/// The colormap as functions over min..max: anchor I at min + I (max - min) / 255, linear
/// between, as makeLut fills the table; opacities as they are (per niivue's sample, which
/// vistf reads as its own reference length). Needs min and max: a colormap without them
/// would have to be stretched over the data, which vistf never does silently.
SeparableTf niivue_to_separable(const NiivueColormap& c, const std::string& name);

/// A JavaScript snippet for a page with a Niivue `nv`: loads `file_name` (served beside the
/// page) as colormap `name` for the first volume, with its window, and sets the gradient
/// exponent vistf fitted (vistf's model of setGradientOpacity).
std::string niivue_apply_script(const std::string& file_name, const std::string& name, double gradient_exponent);

}  // namespace vistf
