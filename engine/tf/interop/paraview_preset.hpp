#pragma once
// ParaView's colour-map/opacity presets (the Color Map Editor's Save/Export): a JSON array
// of objects with Name, ColorSpace, RGBPoints [x, r, g, b, ...] and Points [x, alpha,
// midpoint, sharpness, ...]. A preset has no gradient opacity. Opacities are per unit
// distance of 1 (ParaView's "Scalar Opacity Unit Distance"), x in the data's units.
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/tf/interop/separable_tf.hpp"

namespace vistf {

/// Every preset in the file (an array, or one object), in file order; a colour map without
/// "Points" has no scalar opacity. Throws InputError naming the file, the preset and the field.
std::vector<SeparableTf> parse_paraview_presets(std::string_view text, const std::string& file);
/// The same from the file's JSON, already parsed.
std::vector<SeparableTf> paraview_presets_from(nlohmann::json j, const std::string& file);
/// One preset (an array of one object): colour and scalar opacity; the gradient opacity is
/// left out (ParaView's presets cannot hold it).
std::string write_paraview_preset(const SeparableTf& s);

}  // namespace vistf
