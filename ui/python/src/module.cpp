// The extension module vistf._vistf; the package vistf (ui/python/vistf/__init__.py) re-exports
// it with the few conversions that are Python's own (nibabel images).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "ui/python/src/bindings.hpp"
#include "ui/python/src/errors.hpp"
#include "ui/python/src/session.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_vistf, m) {
    using namespace vistf::python;
    m.doc() = "vistf: importance-driven transfer-function design for volume rendering (the compiled part).";
    m.attr("__version__") = "0.1.0";
    register_errors(m);
    m.def("use_device", &use_device, py::arg("name"),
          "Picks the Vulkan device by a substring of its name (as vistf --device), before the first call that uses it.");
    m.def("device_name", &device_name, "The name of the Vulkan device this process uses (creating its context).");
    m.def("validation_messages", [] { return vistf::python::context().validation_messages(); },
          "The Vulkan validation layers' messages so far (VISTF_VALIDATION=1 turns them on).");
    bind_volume(m);
    bind_tf(m);
    bind_auto_tf(m);
    bind_render(m);
}
