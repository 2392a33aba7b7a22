#include "compute/attention/attention_analysis.hpp"

#include <cmath>

#include "engine/io/gaze_file.hpp"
#include "engine/util/errors.hpp"

namespace vistf::attention {

void validate(const AttentionParams& p) {
    if (p.fixation_files.empty()) throw UsageError("attention: no fixation files given");
    if (!(p.cutoff_cycles >= 0.01 && p.cutoff_cycles <= 10000)) throw InvalidParameter("cutoff", p.cutoff_cycles, "[0.01, 10000]");
    const double s = p.selection.placement.scale;
    if (!(s >= 1e-6 && s <= 1e6)) throw InvalidParameter("stimulus-scale", s, "[1e-6, 1e6]");
}

std::vector<io::GazeRecording> read_fixation_files(const std::vector<std::string>& files, const std::string& stimulus_msg, bool zero_based) {
    io::AscOptions opt;
    opt.stimulus_msg = stimulus_msg;
    std::vector<io::GazeRecording> recordings;
    for (const auto& f : files) recordings.push_back(io::read_gaze_file(f, opt, zero_based));
    return recordings;
}

std::string fixation_summary(const SelectedFixations& sel, const std::string& stimulus) {
    std::string why;
    for (const auto& [reason, n] : sel.dropped_by_reason) why += (why.empty() ? " (" : ", ") + std::to_string(n) + " " + reason;
    if (!why.empty()) why += ")";
    return "fixations" + (stimulus.empty() ? std::string() : " on " + stimulus) + ": " + std::to_string(sel.total.read) + " read, " +
           std::to_string(sel.total.used) + " used, " + std::to_string(sel.total.dropped) + " dropped" + why + "; " +
           std::to_string(sel.participants.size()) + " participants";
}

AttentionResult analyse_attention(int width, int height, const AttentionParams& p, const Progress& progress) {
    validate(p);
    AttentionResult r;
    progress.report("fixations", 0);
    r.recordings = read_fixation_files(p.fixation_files, p.stimulus_msg, p.zero_based);
    r.fixations = select_fixations(r.recordings, width, height, p.selection);
    progress.throw_if_cancelled("attention");
    require_fixations(r.fixations, p.selection.stimulus);
    progress.report("fixation map", 0);
    r.map = fixation_map(r.fixations, p.weighting, p.cutoff_cycles);
    progress.throw_if_cancelled("attention");
    if (!p.aoi_file.empty()) {
        progress.report("aoi", 0);
        r.aois = read_aois(p.aoi_file);
        r.quality = attention_quality(r.map, r.aois);
    }
    progress.report("aoi", 1);
    return r;
}

}  // namespace vistf::attention
