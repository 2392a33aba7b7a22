#include "ui/python/src/python_progress.hpp"

#include <string>

namespace py = pybind11;

namespace vistf::python {

namespace {
// Often enough that Ctrl-C feels immediate, rarely enough that taking the GIL costs nothing.
constexpr auto kSignalCheckInterval = std::chrono::milliseconds(20);
}  // namespace

PythonProgress::PythonProgress(py::object callback) : callback_(std::move(callback)) {
    if (!callback_.is_none() && !PyCallable_Check(callback_.ptr())) throw py::type_error("progress must be None or a callable(stage, fraction)");
}

PythonProgress::~PythonProgress() {
    // The error holds Python objects: released with the GIL (the destructor runs with it held,
    // after run_released has taken it back).
    delete error_;
}

void PythonProgress::keep(py::error_already_set&& e) const {
    const std::lock_guard lock(mutex_);
    cancelled_ = true;
    if (!error_) error_ = new py::error_already_set(std::move(e));
}

void PythonProgress::report(std::string_view stage, double fraction) const {
    if (callback_.is_none()) {
        check_signals();
        return;
    }
    {
        const std::lock_guard lock(mutex_);
        if (cancelled_) return;  // nothing more is reported once the work is to stop
    }
    py::gil_scoped_acquire gil;
    try {
        callback_(std::string(stage), fraction);
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    } catch (py::error_already_set& e) {
        keep(std::move(e));
    }
}

void PythonProgress::check_signals() const {
    {
        const std::lock_guard lock(mutex_);
        const auto now = std::chrono::steady_clock::now();
        if (cancelled_ || now - last_check_ < kSignalCheckInterval) return;
        last_check_ = now;
    }
    py::gil_scoped_acquire gil;
    // Only the main thread runs signal handlers; elsewhere this returns 0 at once.
    if (PyErr_CheckSignals() != 0) keep(py::error_already_set());
}

bool PythonProgress::cancelled() const {
    check_signals();
    const std::lock_guard lock(mutex_);
    return cancelled_;
}

void PythonProgress::rethrow_python_error() const {
    const std::lock_guard lock(mutex_);
    if (error_) {
        py::error_already_set e = std::move(*error_);
        delete error_;
        error_ = nullptr;
        throw e;
    }
}

}  // namespace vistf::python
