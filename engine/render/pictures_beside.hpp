#pragma once
// The pictures a command writes beside its main output (auto-tf's beside TF.json, cluster's
// beside SESSION.json, rules' beside RULES.json and TARGET.nii.gz), each named by a suffix
// that replaces the output's extension. The methods give them as (suffix, picture) pairs.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "engine/render/render_inputs.hpp"

namespace vistf {

using NamedPictures = std::vector<std::pair<std::string, RgbaImage>>;

/// Writes each as a PNG beside `out` ("out/x.json" + "_umatrix.png": "out/x_umatrix.png");
/// returns the paths written, in order.
std::vector<std::string> write_pictures_beside(const std::filesystem::path& out, const NamedPictures& pictures);

/// A picture's name without the underscore and ".png": "_histogram.png" gives "histogram".
std::string picture_name(const std::string& suffix);

}  // namespace vistf
