#pragma once
// vistf's errors as the Python exceptions users expect: a parameter out of range is a
// ValueError naming the keyword argument, a bad file an OSError (vistf.InputError), an output
// that cannot be written an OSError, no usable
// device a RuntimeError (vistf.DeviceError), a cancel KeyboardInterrupt. Nothing aborts the
// interpreter.
#include <pybind11/pybind11.h>

namespace vistf::python {

/// Registers vistf.InputError and vistf.DeviceError and the translator of every vistf error.
void register_errors(pybind11::module_& m);

/// A library parameter name ("newton-step", "the map") as the Python keyword ("newton_step").
std::string keyword_name(const std::string& library_name);

}  // namespace vistf::python
