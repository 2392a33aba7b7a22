#pragma once
// The command line's Progress: a line on stderr per stage that takes longer than a second
// (its percentage at most every 0.5 s while it reports, and "done in X s" when it ends, also
// for a stage that reported nothing in between), silent under --quiet; Ctrl-C asks
// the work to stop (a second Ctrl-C kills the process as usual).
#include <chrono>
#include <mutex>
#include <string>

#include "engine/util/progress.hpp"

namespace vistf::cli {

class StderrProgress : public Progress {
public:
    explicit StderrProgress(bool quiet);
    ~StderrProgress() override;
    StderrProgress(const StderrProgress&) = delete;
    StderrProgress& operator=(const StderrProgress&) = delete;

    void report(std::string_view stage, double fraction) const override;
    bool cancelled() const override;

private:
    using Clock = std::chrono::steady_clock;
    void finish_stage() const;

    bool quiet_;
    mutable std::mutex mutex_;
    mutable std::string stage_;
    mutable Clock::time_point start_, last_print_;
    mutable bool printed_ = false;
};

}  // namespace vistf::cli
