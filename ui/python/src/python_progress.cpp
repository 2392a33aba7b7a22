#include "ui/python/src/python_progress.hpp"

#include <string>

#include <pythread.h>

namespace py = pybind11;

namespace vistf::python {

namespace {
// Often enough that Ctrl-C feels immediate, rarely enough that taking the GIL costs nothing.
constexpr auto kSignalCheckInterval = std::chrono::milliseconds(20);

unsigned long main_thread_ident() { return py::module_::import("threading").attr("main_thread")().attr("ident").cast<unsigned long>(); }
}  // namespace

PythonProgress::PythonProgress(py::object callback) : callback_(std::move(callback)) {
    if (!callback_.is_none() && !PyCallable_Check(callback_.ptr())) throw py::type_error("progress must be None or a callable(stage, fraction)");
    if (const unsigned long self = PyThread_get_thread_ident(); self == main_thread_ident()) signal_thread_ = self;
}

void PythonProgress::keep(py::error_already_set&& e) const {
    const std::lock_guard lock(mutex_);
    cancelled_ = true;
    if (!error_) error_.emplace(std::move(e));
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
    // The thread first, without the GIL: from worker threads (and from a caller that is not the
    // main thread) PyErr_CheckSignals would only return 0.
    if (!signal_thread_ || PyThread_get_thread_ident() != *signal_thread_) return;
    {
        const std::lock_guard lock(mutex_);
        const auto now = std::chrono::steady_clock::now();
        if (cancelled_ || now - last_check_ < kSignalCheckInterval) return;
        last_check_ = now;
    }
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() != 0) keep(py::error_already_set());
}

bool PythonProgress::cancelled() const {
    check_signals();
    const std::lock_guard lock(mutex_);
    return cancelled_;
}

void PythonProgress::rethrow_python_error() const {
    std::optional<py::error_already_set> e;
    {
        const std::lock_guard lock(mutex_);
        e.swap(error_);
    }
    if (e) throw std::move(*e);
}

}  // namespace vistf::python
