// What a command tells the user on stdout (the files it wrote), silenced by --quiet.
#include <cstdarg>
#include <cstdio>

#include "ui/cli/commands.hpp"

#include <nlohmann/json.hpp>

namespace vistf::cli {

void tell(const GlobalOptions& global, const char* format, ...) {
    if (global.quiet) return;
    va_list args;
    va_start(args, format);
    std::vprintf(format, args);
    va_end(args);
}

void warn(const std::vector<std::string>& warnings, nlohmann::json& report) {
    for (const auto& w : warnings) {
        std::fprintf(stderr, "vistf: warning: %s\n", w.c_str());
        report["warnings"].push_back(w);
    }
}

}  // namespace vistf::cli
