// What a command tells the user on stdout (the files it wrote), silenced by --quiet.
#include <cstdarg>
#include <cstdio>

#include "ui/cli/commands.hpp"

namespace vistf::cli {

void tell(const GlobalOptions& global, const char* format, ...) {
    if (global.quiet) return;
    va_list args;
    va_start(args, format);
    std::vprintf(format, args);
    va_end(args);
}

}  // namespace vistf::cli
