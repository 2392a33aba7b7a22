#pragma once
// What every `vistf attention` subcommand shares: reading fixation files (EyeLink ASC or
// CSV, chosen by content), choosing eye and stimulus placement, and reporting what was read.
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "compute/attention/attention_analysis.hpp"
#include "compute/attention/fixation_map.hpp"
#include "compute/attention/fixation_selection.hpp"
#include "engine/io/gaze_recording.hpp"
#include "ui/cli/arg_parser.hpp"

namespace vistf::cli {

extern const char* const kFixationOptionsHelp;

struct FixationInputs {
    std::vector<std::string> files;
    std::string stimulus_msg;
    bool zero_based = false;
    attention::SelectionOptions selection;
    attention::FixationWeighting weighting = attention::FixationWeighting::participants;
    double cutoff = 8.0;
    std::vector<io::GazeRecording> recordings;

    /// Reads the options (before ArgParser::finish).
    void parse_options(ArgParser& args);
    /// After ArgParser::finish (so that a misspelt option is reported as such first).
    void require_files(const ArgParser& args) const;
    /// Reads the files; prints their warnings (counted) to stderr.
    void load();
    /// The options as the attention pipeline's parameters, for `stimulus` (a file name).
    attention::AttentionParams params(const std::string& stimulus) const;
    /// The fixations on `stimulus` (a file name; empty: all) placed on a width x height grid.
    attention::SelectedFixations select(const std::string& stimulus, int width, int height) const;
    /// The binary map of fixations on every stimulus other than `stimulus` (for shuffled AUC
    /// and the information-gain baseline); empty map when there are none.
    attention::Map others_binary(const std::string& stimulus, int width, int height, std::size_t& stimuli) const;
};

/// The fixation options as used (eye, placement, weighting, cut-off, ASC message, CSV base),
/// for a report's "fixation_parameters".
nlohmann::json fixation_parameters(const FixationInputs& in);

/// "fixations_read", "fixations_used", "fixations_dropped", with the breakdown per eye,
/// per trial and by reason, the participants, warnings and notes.
nlohmann::json fixation_report(const attention::SelectedFixations& sel, const std::vector<io::GazeRecording>& recordings);
/// One line on stderr: read, used, dropped and why.
void print_fixation_summary(const attention::SelectedFixations& sel, const std::string& stimulus);
/// The readers' warnings, one line each on stderr.
void print_warnings(const std::vector<io::GazeRecording>& recordings);


}  // namespace vistf::cli
