#include "compute/attention/fixation_selection.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "engine/util/errors.hpp"

namespace vistf::attention {

namespace {

std::string file_name(const std::string& s) {
    const auto slash = s.find_last_of("/\\");
    return slash == std::string::npos ? s : s.substr(slash + 1);
}

char dominant_eye(const io::GazeRecording& rec) {
    double duration[2] = {0, 0};
    std::size_t count[2] = {0, 0};
    for (const auto& f : rec.fixations) {
        const int e = f.eye == 'L' ? 0 : 1;
        duration[e] += f.duration_ms;
        ++count[e];
    }
    if (duration[0] != duration[1]) return duration[0] > duration[1] ? 'L' : 'R';
    return count[0] > count[1] ? 'L' : 'R';
}

}  // namespace

std::string trial_stimulus(const std::string& stimulus, const std::string& image_path) {
    return !stimulus.empty() || image_path.empty() ? stimulus : std::filesystem::path(image_path).filename().string();
}

EyeChoice parse_eye_choice(const std::string& t) {
    if (t == "left" || t == "L") return EyeChoice::left;
    if (t == "right" || t == "R") return EyeChoice::right;
    if (t == "both") return EyeChoice::both;
    if (t == "dominant") return EyeChoice::dominant;
    throw InvalidParameter("eye", t, "left, right, both, dominant");
}

bool same_stimulus(const std::string& a, const std::string& b) { return a == b || file_name(a) == file_name(b); }

void require_fixations(const SelectedFixations& fixations, const std::string& stimulus) {
    if (fixations.total.used > 0) return;
    std::string dropped;  // why, so that a caller who has not printed the summary still sees it
    for (const auto& [reason, n] : fixations.dropped_by_reason) dropped += ", " + std::to_string(n) + " " + reason;
    throw OptionInputError("no fixation falls on " + (stimulus.empty() ? std::string("the stimulus") : literal_in_option_words(stimulus)) + " (" +
                           std::to_string(fixations.total.read) + " read" + dropped +
                           "; check {stimulus} (the image's file name, with its extension), {stimulus-msg}, {eye} and the placement options)");
}

SelectedFixations select_fixations(const std::vector<io::GazeRecording>& recordings, int width, int height, const SelectionOptions& opt) {
    if (width < 1 || height < 1) throw InputError("fixation selection: stimulus size " + std::to_string(width) + " x " + std::to_string(height) + " is empty");
    if (!(opt.placement.scale > 0) || !std::isfinite(opt.placement.scale)) throw InvalidParameter("stimulus-scale", opt.placement.scale, "(0, inf)");
    SelectedFixations sel;
    sel.width = width;
    sel.height = height;
    std::map<std::string, int> participant_of;
    for (const auto& rec : recordings) {
        bool any_named = false;
        for (const auto& t : rec.trials) any_named |= !t.stimulus.empty();
        const bool filter = !opt.stimulus.empty() && any_named;
        if (!opt.stimulus.empty() && !any_named)
            sel.notes.push_back(rec.source + ": no trial names its stimulus (see --stimulus-msg); all trials are used for " + file_name(opt.stimulus));
        char eye = 0;  // 0: both
        if (opt.eye == EyeChoice::left) eye = 'L';
        else if (opt.eye == EyeChoice::right) eye = 'R';
        else if (opt.eye == EyeChoice::dominant) {
            eye = dominant_eye(rec);
            const bool both_eyes = std::any_of(rec.fixations.begin(), rec.fixations.end(), [&](const auto& f) { return f.eye != eye; });
            if (both_eyes) sel.notes.push_back(rec.source + ": dominant eye " + std::string(1, eye) + " (larger total fixation duration)");
        }
        // Stimulus placement on the screen: centred unless given.
        const double s = opt.placement.scale;
        const double ox = opt.placement.offset_x.value_or(rec.screen_width > 0 ? (rec.screen_width - s * width) / 2.0 : 0.0);
        const double oy = opt.placement.offset_y.value_or(rec.screen_height > 0 ? (rec.screen_height - s * height) / 2.0 : 0.0);
        const std::size_t first_trial = sel.per_trial.size();
        for (const auto& t : rec.trials) sel.per_trial.push_back({rec.source, t.id, t.subject, t.stimulus, {}});
        for (const auto& f : rec.fixations) {
            const auto& trial = rec.trials[static_cast<std::size_t>(f.trial)];
            std::string reason;
            int px = 0, py = 0;
            if (filter && !same_stimulus(trial.stimulus, opt.stimulus)) reason = "other_stimulus";
            else if (eye && f.eye != eye) reason = "other_eye";
            else {
                px = static_cast<int>(std::lround((f.x - rec.coordinate_base - ox) / s));
                py = static_cast<int>(std::lround((f.y - rec.coordinate_base - oy) / s));
                if (!std::isfinite(f.x) || !std::isfinite(f.y) || px < 0 || py < 0 || px >= width || py >= height) reason = "outside_stimulus";
            }
            const bool used = reason.empty();
            sel.total.add(used);
            if (rec.eyes_recorded) sel.per_eye[std::string(1, f.eye)].add(used);
            sel.per_trial[first_trial + static_cast<std::size_t>(f.trial)].counts.add(used);
            if (!used) {
                ++sel.dropped_by_reason[reason];
                continue;
            }
            const std::string who = trial.subject.empty() ? rec.source : trial.subject;
            auto it = participant_of.find(who);
            if (it == participant_of.end()) {
                it = participant_of.emplace(who, static_cast<int>(sel.participants.size())).first;
                sel.participants.push_back(who);
            }
            sel.points.push_back({px, py, f.duration_ms, it->second});
        }
    }
    return sel;
}

}  // namespace vistf::attention
