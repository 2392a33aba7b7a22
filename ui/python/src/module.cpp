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
    bind_structures(m);
    bind_cluster(m);
    bind_ncut(m);
    bind_tf_export(m);
    auto rules = m.def_submodule("rules", "The rule-enhanced TF (Wang, Chapter 5): learn rules from labelled slices, apply them to volumes.");
    bind_rules(rules);
    bind_rules_apply(rules);
    auto attention = m.def_submodule("attention", "Attention analysis: fixation maps, attention on areas of interest, rankings, saliency and its metrics.");
    bind_attention(attention);
    bind_attention_rank(attention);
    bind_attention_score(attention);
}
