#pragma once
// Where the files written beside an output go, for every front end alike.
#include <filesystem>
#include <string>

namespace vistf {

/// A file beside `p` named after it: "out/x.json" + "_umatrix.png" -> "out/x_umatrix.png"
/// (".nii.gz" counts as one extension).
std::filesystem::path beside(const std::filesystem::path& p, const std::string& suffix);

}  // namespace vistf
