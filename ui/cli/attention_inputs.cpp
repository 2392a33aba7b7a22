#include "ui/cli/attention_inputs.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "compute/attention/saliency_scores.hpp"
#include "engine/io/gaze_file.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"

namespace vistf::cli {

const char* const kFixationOptionsHelp =
    "fixation options:\n"
    "  --fixations F...       EyeLink ASC files (edf2asc output, plain or .gz) or CSV lists with a\n"
    "                         header naming image,subject,x,y[,duration_ms][,eye]; several allowed.\n"
    "                         Each ASC file is one participant; in a CSV, the subject column says\n"
    "  --stimulus-msg PATTERN ASC message naming a trial's stimulus, e.g. \"IMAGE %s\" or\n"
    "                         \"!V IMGLOAD FILL %s\"; without it all trials count for the stimulus\n"
    "  --stimulus NAME        use the trials that showed NAME (compared by file name; default: the\n"
    "                         --image file name)\n"
    "  --eye left|right|both|dominant   which eye's fixations (default dominant: per recording the\n"
    "                         eye with the larger total fixation duration; ties go to the right)\n"
    "  --stimulus-offset X,Y  screen position of the stimulus's top-left corner (default: centred\n"
    "                         on the screen given by DISPLAY_COORDS; 0,0 for CSV lists)\n"
    "  --stimulus-scale S     screen pixels per stimulus pixel (default 1)\n"
    "  --zero-based           CSV positions are 0-based (default 1-based, as MATLAB and OSIE)\n"
    "  --weighting participants|duration   fixation map from per-participant binary maps summed\n"
    "                         (default, the MIT benchmark's) or from summed fixation durations\n"
    "  --cutoff C             Gaussian low-pass cut-off in cycles per image (default 8)\n"
    "Fixations outside the stimulus are dropped and counted.\n";

void FixationInputs::require_files(const ArgParser& args) const {
    if (files.empty()) throw UsageError("--fixations F... is required (see vistf " + args.command() + " --help)");
}

void FixationInputs::parse_options(ArgParser& args) {
    files = args.list("--fixations");
    if (const auto m = args.value("--stimulus-msg")) stimulus_msg = *m;
    if (const auto s = args.value("--stimulus")) selection.stimulus = *s;
    if (const auto e = args.value("--eye")) selection.eye = attention::parse_eye_choice(*e);
    if (const auto o = args.value("--stimulus-offset")) {
        const auto v = text::parse_doubles(*o, 2);
        if (!v || !std::isfinite((*v)[0]) || !std::isfinite((*v)[1])) throw UsageError("--stimulus-offset must be X,Y in screen pixels, got \"" + *o + "\"");
        selection.placement.offset_x = (*v)[0];
        selection.placement.offset_y = (*v)[1];
    }
    if (const auto s = args.number("--stimulus-scale", 1e-6, 1e6)) selection.placement.scale = *s;
    zero_based = args.flag("--zero-based");
    if (const auto w = args.value("--weighting")) weighting = attention::parse_fixation_weighting(*w);
    if (const auto c = args.number("--cutoff", 0.01, 10000)) cutoff = *c;
}

void FixationInputs::load() {
    recordings = attention::read_fixation_files(files, stimulus_msg, zero_based);
    print_warnings(recordings);
}

attention::AttentionParams FixationInputs::params(const std::string& stimulus) const {
    attention::AttentionParams p;
    p.fixation_files = files;
    p.stimulus_msg = stimulus_msg;
    p.zero_based = zero_based;
    p.selection = selection;
    p.selection.stimulus = stimulus;
    p.weighting = weighting;
    p.cutoff_cycles = cutoff;
    return p;
}

attention::SelectedFixations FixationInputs::select(const std::string& stimulus, int width, int height) const {
    attention::SelectionOptions opt = selection;
    opt.stimulus = stimulus;
    return attention::select_fixations(recordings, width, height, opt);
}

attention::Map FixationInputs::others_binary(const std::string& stimulus, int width, int height, std::size_t& stimuli) const {
    return attention::other_stimuli_fixations(recordings, stimulus, width, height, selection, stimuli);
}

nlohmann::json fixation_parameters(const FixationInputs& in) {
    static const char* const eyes[] = {"left", "right", "both", "dominant"};
    const auto& place = in.selection.placement;
    nlohmann::json j = {{"eye", eyes[static_cast<int>(in.selection.eye)]},
                        {"weighting", attention::fixation_weighting_name(in.weighting)},
                        {"cutoff_cycles", in.cutoff},
                        {"stimulus_scale", place.scale},
                        {"zero_based", in.zero_based},
                        {"stimulus_msg", in.stimulus_msg}};
    j["stimulus_offset"] = place.offset_x && place.offset_y ? nlohmann::json({*place.offset_x, *place.offset_y}) : nlohmann::json("centred on the screen");
    return j;
}

nlohmann::json fixation_report(const attention::SelectedFixations& sel, const std::vector<io::GazeRecording>& recordings) {
    auto counts = [](const attention::FixationCounts& c) { return nlohmann::json{{"read", c.read}, {"used", c.used}, {"dropped", c.dropped}}; };
    nlohmann::json j;
    j["fixations_read"] = sel.total.read;
    j["fixations_used"] = sel.total.used;
    j["fixations_dropped"] = sel.total.dropped;
    j["dropped_by_reason"] = sel.dropped_by_reason;
    for (const auto& [eye, c] : sel.per_eye) j["per_eye"][eye] = counts(c);  // only when the input names eyes
    j["per_trial"] = nlohmann::json::array();
    for (const auto& t : sel.per_trial) {
        auto row = counts(t.counts);
        row["source"] = t.source;
        row["trial"] = t.trial;
        row["subject"] = t.subject;
        row["stimulus"] = t.stimulus;
        j["per_trial"].push_back(row);
    }
    j["participants"] = sel.participants;
    j["notes"] = sel.notes;
    nlohmann::json files = nlohmann::json::array();
    for (const auto& r : recordings)
        files.push_back({{"file", r.source}, {"trials", r.trials.size()}, {"fixations", r.fixations.size()}, {"screen", {r.screen_width, r.screen_height}}, {"warnings", r.warnings}});
    j["fixation_files"] = files;
    return j;
}

void print_fixation_summary(const attention::SelectedFixations& sel, const std::string& stimulus) {
    std::fprintf(stderr, "%s\n", attention::fixation_summary(sel, stimulus).c_str());
    for (const auto& n : sel.notes) std::fprintf(stderr, "  %s\n", n.c_str());
}

void print_warnings(const std::vector<io::GazeRecording>& recordings) {
    for (const auto& rec : recordings)
        for (const auto& w : rec.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
}

}  // namespace vistf::cli
