#pragma once
// The message a viewer script is refused with ("" when it is accepted), for tests of the
// script's checks.
#include <string>

#include "engine/util/errors.hpp"
#include "ui/viewer/script.hpp"

namespace vistf::viewer {

inline std::string script_error(const std::string& text) {
    try {
        parse_script(text, "s.json");
    } catch (const UsageError& e) {
        return e.what();
    }
    return "";
}

}  // namespace vistf::viewer
