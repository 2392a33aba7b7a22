#pragma once
// How every reader of another tool's JSON starts: the text parsed, or an InputError naming
// the file (nlohmann's out_of_range for a number that overflows too, not only parse_error).
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "engine/util/errors.hpp"

namespace vistf {

inline nlohmann::json parse_json_input(std::string_view text, const std::string& file) {
    try {
        return nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
        throw InputError(file + ": not valid JSON (" + e.what() + ")");
    }
}

}  // namespace vistf
