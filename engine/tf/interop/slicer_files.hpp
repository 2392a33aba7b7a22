#pragma once
// 3D Slicer's volume properties: the .vp text file (9 lines), the .vp.json file (its schema
// volume-property-schema-v1.0.0.json, the default since Slicer 5.10) and the
// <VolumeProperty> elements of presets.xml. Readers throw InputError naming the file and
// the line, attribute or field; they read what Slicer writes and nothing looser.
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/tf/interop/separable_tf.hpp"

namespace vistf {

/// `.vp`: interpolation, shade, diffuse, ambient, specular, specular power, then the scalar
/// opacity, gradient opacity and colour functions as count-prefixed value lists.
SeparableTf parse_slicer_vp(std::string_view text, const std::string& file);
/// Opacities per 1 mm: a .vp has no unit distance, and Slicer's is VTK's default of 1.
std::string write_slicer_vp(const SeparableTf& s);

SeparableTf parse_slicer_vp_json(std::string_view text, const std::string& file);
/// The same from the file's JSON, already parsed.
SeparableTf slicer_vp_json_from(const nlohmann::json& j, const std::string& file);
std::string write_slicer_vp_json(const SeparableTf& s);

/// Every <VolumeProperty> of a presets.xml (or MRML scene), in file order.
std::vector<SeparableTf> parse_slicer_presets(std::string_view xml, const std::string& file);
/// One element as presets.xml has it (for a user's own presets file).
std::string write_slicer_preset_element(const SeparableTf& s);

/// A count-prefixed function string ("8 -17 0 13 0 ..."): `stride` values per point.
/// Throws InputError naming `where`.
std::vector<double> parse_counted_values(std::string_view text, std::size_t stride, const std::string& where);

}  // namespace vistf
