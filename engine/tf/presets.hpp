#pragma once
// Transfer-function presets shipped in assets/tf and embedded in the binary.
#include <optional>
#include <string>
#include <vector>

#include "engine/tf/transfer_function.hpp"

namespace vistf {

std::vector<std::string> preset_names();
/// The preset called `name` ("ct-bone", "ct-soft-tissue", "mr-brain", ...), if any.
std::optional<TransferFunction> find_preset(const std::string& name);
/// A file path, or a preset name; throws UsageError naming both possibilities.
TransferFunction load_tf_or_preset(const std::string& path_or_name);

}  // namespace vistf
