#pragma once
// `--importance FILE`: the importance of each cluster for the overview's visibility target, a
// JSON array of one weight >= 0 per cluster in id order. Host only, so that it can be fuzzed.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace vistf {

/// Throws InputError naming `name` when `text` is not such an array.
std::vector<double> parse_importance_weights(std::string_view text, const std::string& name);
/// The file read and parsed; throws InputError naming it.
std::vector<double> load_importance_weights(const std::filesystem::path& path);

}  // namespace vistf
