#include "compute/attention/saliency_scores.hpp"

#include <algorithm>
#include <filesystem>

#include "compute/attention/fixation_map.hpp"
#include "compute/attention/saliency_metrics.hpp"

namespace vistf::attention {

namespace {

std::string file_name(const std::string& s) { return std::filesystem::path(s).filename().string(); }

}  // namespace

std::set<std::string> named_stimuli(const std::vector<io::GazeRecording>& recordings) {
    std::set<std::string> names;
    for (const auto& rec : recordings)
        for (const auto& t : rec.trials)
            if (!t.stimulus.empty()) names.insert(file_name(t.stimulus));
    return names;
}

Map other_stimuli_fixations(const std::vector<io::GazeRecording>& recordings, const std::string& stimulus, int width, int height,
                            const SelectionOptions& options, std::size_t& stimuli) {
    std::set<std::string> names;
    for (const auto& rec : recordings)
        for (const auto& t : rec.trials)
            if (!t.stimulus.empty() && !same_stimulus(t.stimulus, stimulus)) names.insert(file_name(t.stimulus));
    stimuli = names.size();
    Map other(width, height);
    for (const auto& name : names) {
        SelectionOptions opt = options;
        opt.stimulus = name;
        const auto m = binary_fixation_map(select_fixations(recordings, width, height, opt));
        for (std::size_t i = 0; i < m.size(); ++i) other.v[i] = std::max(other.v[i], m.v[i]);
    }
    return other;
}

SaliencyScores saliency_scores(const std::vector<std::string>& wanted, const SaliencyScoreInputs& in) {
    const Map& sal = *in.saliency;
    const Map& fixated = *in.fixated;
    const Map& fc = *in.fixation_map;
    const Map& other = *in.other;
    SaliencyScores s;
    for (const auto& name : wanted) {
        if (name == "auc_judd") s.metrics[name] = auc_judd(sal, fixated);
        else if (name == "auc_judd_jitter") s.metrics[name] = auc_judd(sal, fixated, true, in.seed);
        else if (name == "auc_borji") s.metrics[name] = auc_borji(sal, fixated, in.splits, 0.1, in.seed);
        else if (name == "auc_shuffled") {
            if (in.other_stimuli == 0 || sum(other) == 0) s.skipped[name] = "no fixations on other stimuli in the fixation files";
            else s.metrics[name] = auc_shuffled(sal, fixated, other, in.splits, 0.1, in.seed);
        } else if (name == "nss") s.metrics[name] = nss(sal, fixated);
        else if (name == "cc") s.metrics[name] = cc(sal, fc);
        else if (name == "sim") s.metrics[name] = sim(sal, fc);
        else if (name == "kl") s.metrics[name] = kl_divergence(sal, fc);
        else if (name == "ig") {
            if (in.baseline) s.metrics[name] = information_gain(sal, fixated, *in.baseline);
            else if (in.other_stimuli > 0 && sum(other) > 0) {
                s.ig_baseline = "fixation map of the " + std::to_string(in.other_stimuli) + " other stimuli";
                s.metrics[name] = information_gain(sal, fixated, min_max_normalized(mit_gaussian_blur(other, in.cutoff_cycles)));
            } else s.skipped[name] = "needs --baseline or fixations on other stimuli";
        }
    }
    return s;
}

}  // namespace vistf::attention
