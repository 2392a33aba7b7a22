#pragma once
// Long calls from Python: the GIL is released for the work, progress goes to an optional
// callback(stage, fraction), and Ctrl-C (or an exception the callback raises) cancels the work
// at its next check, re-raised in Python as it was raised.
#include <chrono>
#include <mutex>
#include <optional>
#include <utility>

#include <pybind11/pybind11.h>

#include "engine/util/progress.hpp"

namespace vistf::python {

class PythonProgress : public Progress {
public:
    /// `callback`: None or callable(stage: str, fraction: float). Constructed with the GIL
    /// held, on the thread that makes the call.
    explicit PythonProgress(pybind11::object callback);
    /// With the GIL held (run_released takes it back before its progress goes).
    ~PythonProgress() override = default;
    void report(std::string_view stage, double fraction) const override;
    bool cancelled() const override;
    /// With the GIL held: raises the Python error that stopped the work, if one did.
    void rethrow_python_error() const;

private:
    /// Runs the handlers of pending signals (KeyboardInterrupt) at most every few ms, and only
    /// on the thread that made the call when that is the interpreter's main thread: Python runs
    /// signal handlers there alone, so elsewhere taking the GIL for it would be wasted.
    void check_signals() const;
    void keep(pybind11::error_already_set&& e) const;

    pybind11::object callback_;
    /// The thread whose checks run signal handlers: the caller's, if it is the main thread.
    std::optional<unsigned long> signal_thread_;
    mutable std::mutex mutex_;  // the three below; report() may come from worker threads
    mutable bool cancelled_ = false;
    mutable std::optional<pybind11::error_already_set> error_;  // the first error raised
    mutable std::chrono::steady_clock::time_point last_check_{};
};

/// Runs `work(progress)` with the GIL released and returns its result; Python errors raised
/// by the callback or by Ctrl-C during it are raised again once the work has stopped.
template <class F>
auto run_released(pybind11::object callback, F&& work) {
    PythonProgress progress(std::move(callback));
    std::optional<decltype(work(std::declval<const Progress&>()))> result;
    try {
        pybind11::gil_scoped_release release;
        result.emplace(std::forward<F>(work)(static_cast<const Progress&>(progress)));
    } catch (const Cancelled&) {
        progress.rethrow_python_error();  // the KeyboardInterrupt or the callback's exception
        throw;
    }
    progress.rethrow_python_error();  // raised by the callback after the last check
    return std::move(*result);
}

}  // namespace vistf::python
