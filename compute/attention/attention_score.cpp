#include "compute/attention/attention_score.hpp"

#include <algorithm>
#include <iterator>

#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"
#include "compute/attention/image_files.hpp"

namespace vistf::attention {

std::vector<std::string> saliency_metric_names(const std::vector<std::string>& names) {
    if (names.size() == 1 && text::lower(names[0]) == "all") return {std::begin(kSaliencyMetricNames), std::end(kSaliencyMetricNames)};
    std::vector<std::string> wanted;
    for (const auto& n : names) {
        const std::string name = text::lower(n);
        if (std::find(std::begin(kSaliencyMetricNames), std::end(kSaliencyMetricNames), name) == std::end(kSaliencyMetricNames))
            throw OptionError("{metrics}: unknown metric \"" + literal_in_option_words(name) + "\" (auc_judd, auc_judd_jitter, auc_borji, auc_shuffled, nss, cc, sim, kl, ig, or all)");
        wanted.push_back(name);
    }
    if (wanted.empty()) throw OptionError("{metrics}: no metric named (auc_judd, ..., ig, or all)");
    return wanted;
}

std::vector<std::string> saliency_metric_names(const std::string& list) {
    std::vector<std::string> names;
    for (const auto& t : text::split(list, ", ")) names.emplace_back(t);
    return saliency_metric_names(names);
}

bool takes_baseline(const std::vector<std::string>& metrics) { return std::find(metrics.begin(), metrics.end(), "ig") != metrics.end(); }

Map read_saliency_map(const std::filesystem::path& path, std::vector<std::string>& warnings) {
    bool colour = false;
    Map m = read_grey_map_noting_colour(path, colour);
    if (colour)
        warnings.push_back("saliency map " + path.string() + " is a colour picture (its red, green and blue differ); a saliency map is grey, so it is "
                           "read as the mean of its channels. Is it the stimulus itself?");
    return m;
}

ScoreResult score_saliency(const ScoreInputs& in, const ScoreParams& p) {
    if (p.splits < 1 || p.splits > 100000) throw InvalidParameter("splits", p.splits, "1..100000");
    const auto& recordings = in.recordings;
    ScoreResult r;
    r.width = p.image_size ? (*p.image_size)[0] : in.saliency.width;
    r.height = p.image_size ? (*p.image_size)[1] : in.saliency.height;
    if (p.all_images && !p.selection.stimulus.empty()) throw OptionError("score: give {stimulus} or {all-images=True}, not both");
    // All images: every stimulus's fixations, on the image's grid when one is given.
    r.stimulus = p.all_images ? std::string() : p.selection.stimulus.empty() ? p.image_name : p.selection.stimulus;
    if (r.stimulus.empty() && !p.all_images) {
        // Pooling the fixations of several stimuli against one saliency map is rarely meant.
        const auto names = named_stimuli(recordings);
        if (names.size() > 1)
            throw OptionError("score: the fixation files hold " + std::to_string(names.size()) + " stimuli (" + literal_in_option_words(*names.begin()) +
                              ", ...); name one with " +
                              "{image} or {stimulus}, or pool them all with {all-images=True}");
    }
    SelectionOptions selection = p.selection;
    selection.stimulus = r.stimulus;
    r.fixations = select_fixations(recordings, r.width, r.height, selection);
    require_fixations(r.fixations, r.stimulus);
    const Map fixated = binary_fixation_map(r.fixations);
    const Map built = in.fixation_map ? Map() : fixation_map(r.fixations, p.weighting, p.cutoff_cycles);
    const Map& fc = in.fixation_map ? *in.fixation_map : built;
    if (!fc.same_size(fixated)) {
        const std::string sizes = " is " + std::to_string(fc.width) + " x " + std::to_string(fc.height) + ", the grid " + std::to_string(r.width) + " x " +
                                  std::to_string(r.height) + " (the stimulus image's size, else the saliency map's)";
        if (in.fixation_map_file.empty()) throw OptionError("{fixation-map}" + sizes);
        throw InputError(in.fixation_map_file + ": the fixation map" + sizes);
    }
    const Map other = other_stimuli_fixations(recordings, r.stimulus, r.width, r.height, p.selection, r.other_stimuli);
    r.scores = saliency_scores(p.metrics, {&in.saliency, &fixated, &fc, &other, r.other_stimuli, takes_baseline(p.metrics) ? in.baseline : nullptr, p.cutoff_cycles, p.splits, p.seed});
    r.fixated_pixels = sum(fixated);
    return r;
}

}  // namespace vistf::attention
