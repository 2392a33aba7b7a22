#pragma once
// `vistf attention score` below its front ends: from a saliency map and the fixation files'
// recordings to the saliency-benchmark metrics. It settles the grid (the stimulus image's size,
// else the map's), which trials count (the named stimulus, the image's name, or all of them on
// purpose), the binary and continuous fixation maps, and the other stimuli's fixations.
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "compute/attention/fixation_map.hpp"
#include "compute/attention/fixation_selection.hpp"
#include "compute/attention/map.hpp"
#include "compute/attention/saliency_scores.hpp"
#include "engine/io/gaze_recording.hpp"

namespace vistf::attention {

/// "all", or names of kSaliencyMetricNames in any case; an unknown one is an OptionError
/// naming {metrics}.
std::vector<std::string> saliency_metric_names(const std::vector<std::string>& names);
/// A comma- or space-separated list, or "all".
std::vector<std::string> saliency_metric_names(const std::string& list);

/// Whether information gain is among `metrics`, so that its baseline map is read.
bool takes_baseline(const std::vector<std::string>& metrics);

/// A saliency map read from a grey picture; a colour one (its channels differ) is read as
/// their mean, with a warning that it may be the stimulus given by mistake.
Map read_saliency_map(const std::filesystem::path& path, std::vector<std::string>& warnings);

struct ScoreParams {
    std::vector<std::string> metrics;  ///< saliency_metric_names
    SelectionOptions selection;        ///< .stimulus: the trials to take; empty: the image's
    std::optional<std::array<int, 2>> image_size;  ///< the stimulus image's, the grid; none: the map's
    std::string image_name;            ///< the stimulus image's file name, when there is one
    bool all_images = false;           ///< pool every stimulus's fixations (the image, if any, is the grid)
    FixationWeighting weighting = FixationWeighting::participants;
    double cutoff_cycles = 8.0;
    int splits = 100;                  ///< of the random AUCs
    std::uint64_t seed = 1;
};

struct ScoreInputs {
    const Map& saliency;
    const std::vector<io::GazeRecording>& recordings;
    const Map* fixation_map = nullptr;  ///< the continuous map given; null: built as fixmap does
    std::string fixation_map_file;      ///< the file it was read from; empty: it came as an array
    const Map* baseline = nullptr;      ///< information gain's; null: the other stimuli's fixations
};

struct ScoreResult {
    SaliencyScores scores;
    SelectedFixations fixations;
    std::string stimulus;  ///< the trials scored; empty: all
    int width = 0, height = 0;
    double fixated_pixels = 0;
    std::size_t other_stimuli = 0;
};

/// Throws OptionError when the files hold several stimuli and none is named (nor all_images),
/// InputError when no fixation falls on the stimulus, and when the fixation map is not on the
/// grid an InputError naming its file (or, for an array, an OptionError naming {fixation-map}).
ScoreResult score_saliency(const ScoreInputs& in, const ScoreParams& p);

}  // namespace vistf::attention
