#include "engine/tf/presets.hpp"

#include <filesystem>
#include <map>

#include "engine/util/errors.hpp"

namespace vistf {

const std::map<std::string, std::string>& embedded_presets();  // generated

std::vector<std::string> preset_names() {
    std::vector<std::string> names;
    for (const auto& [name, text] : embedded_presets()) names.push_back(name);
    return names;
}

std::optional<TransferFunction> find_preset(const std::string& name) {
    const auto& p = embedded_presets();
    const auto it = p.find(name);
    if (it == p.end()) return std::nullopt;
    return parse_transfer_function(nlohmann::json::parse(it->second), "preset " + name);
}

TransferFunction load_tf_or_preset(const std::string& path_or_name) {
    std::error_code ec;
    if (std::filesystem::exists(path_or_name, ec)) return load_transfer_function(path_or_name);
    if (auto tf = find_preset(path_or_name)) return *tf;
    std::string names;
    for (const auto& n : preset_names()) names += " " + n;
    throw UsageError("--tf \"" + path_or_name + "\" is neither a file nor a preset (presets:" + names + ")");
}

}  // namespace vistf
