#include "engine/util/progress.hpp"

#include <string>

namespace vistf {

void Progress::report(std::string_view, double) const {}

bool Progress::cancelled() const { return false; }

void Progress::throw_if_cancelled(std::string_view where) const {
    if (cancelled()) throw Cancelled("cancelled during " + std::string(where) + "; nothing was written");
}

const Progress& Progress::none() {
    static const Progress silent;
    return silent;
}

}  // namespace vistf
