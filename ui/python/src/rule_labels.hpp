#pragma once
// The labels vistf.rules.learn and vistf.rules.apply take, as `vistf rules` reads --labels,
// --slices, --axis and --target-label: a label volume (vistf.Volume or path) on the volume's
// grid, or PNG masks of the slices (bind_rules.cpp defines it).
#include <optional>
#include <string>
#include <vector>

#include <pybind11/pybind11.h>

#include "compute/rules/slice_labels.hpp"
#include "engine/volume/volume.hpp"

namespace vistf::python {

struct RuleLabels {
    SliceLabels slices;
    std::optional<std::vector<std::uint8_t>> truth;  ///< the whole label volume's target, with a volume
    std::string name;                                ///< as the template's provenance names them
};

/// `labels` None: nullopt. `slices`: None, a list of ints or "40,60,80"; `axis`: "x", "y" or "z".
std::optional<RuleLabels> rule_labels(const pybind11::object& labels, const pybind11::object& slices, const std::string& axis,
                                      std::optional<double> target_label, const Volume& volume);

/// "x", "y", "z" as 0, 1, 2; ValueError naming axis otherwise.
int axis_argument(const std::string& axis);

}  // namespace vistf::python
