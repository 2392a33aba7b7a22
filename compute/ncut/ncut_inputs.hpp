#pragma once
// What `vistf ncut` takes and writes besides the cut itself, for every front end: its methods by
// name, a map with its optional mask as the cut's input, and where the labels' CSV goes.
#include <filesystem>
#include <string>

#include "compute/ncut/ncut.hpp"
#include "engine/io/map_io.hpp"

namespace vistf {

/// "multiclass" or "recursive"; throws OptionError naming {method}.
NcutParams::Method parse_ncut_method(const std::string& name);
/// "auto", "shift-invert", "lanczos" or "dense"; throws OptionError naming {eigen-method}.
EigenMethod parse_eigen_method(const std::string& name);

/// The map, with the pixels where `mask` (may be null) is not positive left out. A mask of
/// another size is an InputError naming `mask_file`, or an OptionError naming {mask} when it
/// came as an array (`mask_file` empty).
NcutInput ncut_input(const io::Map2D& map, const io::Map2D* mask, const std::string& mask_file);

/// LABELS.png's labels as CSV beside it: LABELS.csv.
std::filesystem::path ncut_labels_csv(const std::filesystem::path& labels_png);

}  // namespace vistf
