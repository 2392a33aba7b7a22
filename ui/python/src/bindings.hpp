#pragma once
// The parts of the module, one file each; module.cpp calls them in this order (the classes
// before the calls that take them).
#include <string>
#include <vector>

#include <pybind11/pybind11.h>

namespace vistf::python {

void bind_volume(pybind11::module_& m);
void bind_tf(pybind11::module_& m);
void bind_auto_tf(pybind11::module_& m);
void bind_render(pybind11::module_& m);

/// Each of `warnings` as a Python UserWarning (the CLI prints them on stderr).
void warn_all(const std::vector<std::string>& warnings);

}  // namespace vistf::python
