#pragma once
// The saliency-benchmark metrics of one saliency map against the fixations on its stimulus,
// chosen by name, as `vistf attention score` (and the Python module) computes them: which
// metrics need what, which are skipped and why, and which baseline information gain takes.
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "compute/attention/fixation_selection.hpp"
#include "compute/attention/map.hpp"
#include "engine/io/gaze_recording.hpp"

namespace vistf::attention {

/// Every metric, in the order "all" computes them.
inline constexpr const char* kSaliencyMetricNames[] = {"auc_judd", "auc_judd_jitter", "auc_borji", "auc_shuffled", "nss", "cc", "sim", "kl", "ig"};

/// The stimuli the recordings' trials name, as file names ("img/1001.jpg" -> "1001.jpg").
std::set<std::string> named_stimuli(const std::vector<io::GazeRecording>& recordings);

/// The binary map (each fixated pixel 1) of the fixations on every stimulus the recordings name
/// other than `stimulus`, each selected as `options` says on a width x height grid: shuffled
/// AUC's negatives and information gain's default baseline. `stimuli` is how many there were.
Map other_stimuli_fixations(const std::vector<io::GazeRecording>& recordings, const std::string& stimulus, int width, int height,
                            const SelectionOptions& options, std::size_t& stimuli);

struct SaliencyScoreInputs {
    const Map* saliency = nullptr;      ///< S
    const Map* fixated = nullptr;       ///< B, the binary fixation map
    const Map* fixation_map = nullptr;  ///< Fc, the continuous one (cc, sim, kl)
    const Map* other = nullptr;         ///< other_stimuli_fixations
    std::size_t other_stimuli = 0;
    const Map* baseline = nullptr;      ///< information gain's baseline; null: from `other`
    double cutoff_cycles = 8.0;         ///< of the MIT blur, for the baseline made from `other`
    int splits = 100;                   ///< AUC-Borji and shuffled AUC
    std::uint64_t seed = 1;
};

struct SaliencyScores {
    std::map<std::string, double> metrics;       ///< by name
    std::map<std::string, std::string> skipped;  ///< by name: why
    std::string ig_baseline;                     ///< what ig was measured over when not `baseline`; empty otherwise
};

/// `metrics`: names of kSaliencyMetricNames (unknown ones are ignored). auc_shuffled needs
/// fixations on other stimuli; ig needs a baseline or them; otherwise they are skipped.
SaliencyScores saliency_scores(const std::vector<std::string>& metrics, const SaliencyScoreInputs& in);

}  // namespace vistf::attention
