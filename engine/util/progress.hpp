#pragma once
// Progress and cancellation for long work. Library code reports to the Progress its caller
// passes down and never prints: front ends decide what to show (ui/cli prints lines on
// stderr, the viewer draws a bar). Cancellation is polled between dispatches, slices and
// iterations; work that stops throws Cancelled before writing anything.
#include <string_view>

#include "engine/util/errors.hpp"

namespace vistf {

class Progress {
public:
    virtual ~Progress() = default;
    /// `stage` names the step ("decompressing x.nii.gz", "visibility", "newton"); `fraction`
    /// is how much of that stage is done, in [0, 1]. Stages follow one another.
    virtual void report(std::string_view stage, double fraction) const;
    /// True once the caller has asked the work to stop.
    virtual bool cancelled() const;
    /// Throws Cancelled (naming `where`) if cancelled(); call between units of work.
    void throw_if_cancelled(std::string_view where) const;
    /// Reports nothing and never cancels: the default for callers that do not watch.
    static const Progress& none();
};

/// The caller cancelled the work (exit 130, as for an interrupt).
struct Cancelled : Error {
    explicit Cancelled(const std::string& what) : Error(ExitCode::cancelled, what) {}
};

}  // namespace vistf
