#pragma once
// The labels vistf.rules.learn and vistf.rules.apply take, as `vistf rules` reads --labels,
// --slices, --axis and --target-label: a label volume (vistf.Volume or path) on the volume's
// grid, or PNG masks of the slices (compute/rules/rule_labels reads them; bind_rules.cpp
// converts the arguments).
#include <optional>
#include <string>

#include <pybind11/pybind11.h>

#include "compute/rules/rule_labels.hpp"
#include "engine/volume/volume.hpp"

namespace vistf::python {

/// `labels` None: nullopt. `slices`: None, a list of ints or "40,60,80"; `axis`: "x", "y" or "z".
std::optional<RuleLabels> rule_labels(const pybind11::object& labels, const pybind11::object& slices, const std::string& axis,
                                      std::optional<double> target_label, const Volume& volume);

}  // namespace vistf::python
