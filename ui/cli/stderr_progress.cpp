#include "ui/cli/stderr_progress.hpp"

#include <algorithm>
#include <csignal>
#include <cstdio>

namespace vistf::cli {

namespace {

volatile std::sig_atomic_t g_interrupted = 0;

extern "C" void on_interrupt(int) {
    g_interrupted = 1;
    std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C ends the process at once
}

}  // namespace

StderrProgress::StderrProgress(bool quiet) : quiet_(quiet) { std::signal(SIGINT, on_interrupt); }

StderrProgress::~StderrProgress() {
    std::signal(SIGINT, SIG_DFL);
    const std::lock_guard lock(mutex_);
    finish_stage();
}

void StderrProgress::finish_stage() const {
    // A line for every stage that took a second or more, even one that reported no fraction
    // in between (a single long GPU submission, an eigensolve).
    const double took = std::chrono::duration<double>(Clock::now() - start_).count();
    if (!stage_.empty() && (printed_ || took >= 1.0) && !quiet_ && !cancelled()) std::fprintf(stderr, "%s: done in %.1f s\n", stage_.c_str(), took);
    printed_ = false;
}

void StderrProgress::report(std::string_view stage, double fraction) const {
    const std::lock_guard lock(mutex_);
    const auto now = Clock::now();
    if (stage != stage_) {
        finish_stage();
        stage_ = stage;
        start_ = last_print_ = now;
    }
    if (fraction >= 1) {  // done now: what follows until the next stage is not its time
        finish_stage();
        stage_.clear();
        return;
    }
    if (quiet_ || now - start_ < std::chrono::seconds(1) || now - last_print_ < std::chrono::milliseconds(500)) return;
    last_print_ = now;
    printed_ = true;
    std::fprintf(stderr, "%s: %3.0f%%\n", stage_.c_str(), 100.0 * std::clamp(fraction, 0.0, 1.0));
}

bool StderrProgress::cancelled() const { return g_interrupted != 0; }

}  // namespace vistf::cli
