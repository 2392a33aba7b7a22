#include "engine/util/progress.hpp"

#include <atomic>
#include <cstdio>

namespace vistf {

namespace {
std::atomic<bool> g_enabled{true};
}

void Progress::set_enabled(bool enabled) { g_enabled = enabled; }

Progress::Progress(std::string label, double total)
    : label_(std::move(label)), total_(total > 0 ? total : 1), start_(Clock::now()), last_print_(start_) {}

void Progress::update(double done) {
    if (!g_enabled) return;
    const auto now = Clock::now();
    if (now - start_ < std::chrono::seconds(1) || now - last_print_ < std::chrono::milliseconds(500)) return;
    last_print_ = now;
    printed_ = true;
    std::fprintf(stderr, "%s: %3.0f%%\n", label_.c_str(), 100.0 * done / total_);
}

Progress::~Progress() {
    if (!printed_ || !g_enabled) return;
    const double s = std::chrono::duration<double>(Clock::now() - start_).count();
    std::fprintf(stderr, "%s: done in %.1f s\n", label_.c_str(), s);
}

}  // namespace vistf
