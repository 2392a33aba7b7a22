#pragma once
// Progress on stderr for work that takes longer than a second: silent for quick jobs,
// then a percentage line at most every 0.5 s, and a final "done" line.
#include <chrono>
#include <string>

namespace vistf {

class Progress {
public:
    /// `label` names the work ("reading engine.nii.gz"); `total` is in arbitrary units.
    Progress(std::string label, double total);
    ~Progress();
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    void update(double done);
    /// Globally silences progress (tests, --quiet).
    static void set_enabled(bool enabled);

private:
    using Clock = std::chrono::steady_clock;
    std::string label_;
    double total_;
    Clock::time_point start_;
    Clock::time_point last_print_;
    bool printed_ = false;
};

}  // namespace vistf
