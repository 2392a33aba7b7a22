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
void bind_structures(pybind11::module_& m);  // vistf.ClusterSession and vistf.structures
void bind_cluster(pybind11::module_& m);
void bind_ncut(pybind11::module_& m);
void bind_tf_export(pybind11::module_& m);  // vistf.tf_export, tf_import, tf_list
/// The submodule vistf.rules: RuleTemplate, learn.
void bind_rules(pybind11::module_& rules);
/// vistf.rules.apply.
void bind_rules_apply(pybind11::module_& rules);
/// The submodule vistf.attention: fixmap, aoi, rank, saliency and the map and image helpers.
void bind_attention(pybind11::module_& attention);
/// vistf.attention.score.
void bind_attention_score(pybind11::module_& attention);
/// vistf.attention.rank and vistf.attention.saliency.
void bind_attention_rank(pybind11::module_& attention);

/// Each of `warnings` as a Python UserWarning (the CLI prints them on stderr).
void warn_all(const std::vector<std::string>& warnings);

}  // namespace vistf::python
