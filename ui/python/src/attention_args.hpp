#pragma once
// The fixation options every vistf.attention call takes, as `vistf attention`'s (fixations,
// stimulus_msg, stimulus, eye, stimulus_offset, stimulus_scale, zero_based, weighting,
// cutoff), and the Python form of what was read (bind_attention.cpp defines them).
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/pybind11.h>

#include "compute/attention/aoi.hpp"
#include "compute/attention/attention_analysis.hpp"
#include "compute/attention/image_files.hpp"

namespace vistf::python {

/// The options as the attention pipeline's parameters (its stimulus unset); checked by the
/// library's validate(). `fixations`: one path or a list of them.
attention::AttentionParams fixation_params(const pybind11::object& fixations, const std::string& stimulus_msg, const std::optional<std::string>& stimulus,
                                           const std::string& eye, const std::optional<std::array<double, 2>>& stimulus_offset, double stimulus_scale,
                                           bool zero_based, const std::string& weighting, double cutoff);

/// The readers' warnings, each a UserWarning (the CLI prints them on stderr).
void warn_recordings(const std::vector<io::GazeRecording>& recordings);

/// Per file: file, trials, fixations, screen (width, height), warnings.
pybind11::list recordings_table(const std::vector<io::GazeRecording>& recordings);

/// An AttentionQuality as {"aois": [{name, importance, ap, pixels}], "ap_outside", "q"}.
pybind11::dict quality_dict(const attention::AttentionQuality& q);

/// The fixation keywords with the CLI's defaults, after `fixations` (pybind11 py::arg list).
#define VISTF_FIXATION_ARGS                                                                                                                      \
    py::arg("stimulus_msg") = "", py::arg("stimulus") = py::none(), py::arg("eye") = "dominant", py::arg("stimulus_offset") = py::none(),        \
        py::arg("stimulus_scale") = attention::Placement{}.scale, py::arg("zero_based") = false, py::arg("weighting") = "participants",          \
        py::arg("cutoff") = attention::AttentionParams{}.cutoff_cycles

/// The fixation options' docstring lines.
extern const char* const kFixationKeywordsDoc;

}  // namespace vistf::python
