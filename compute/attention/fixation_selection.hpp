#pragma once
// From recordings to the fixated pixels of one stimulus: choose the eye, keep the trials
// that showed the stimulus, map screen coordinates onto the stimulus (offset, scale) and
// drop what falls outside it, counting every fixation read, used and dropped (and why).
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/io/gaze_recording.hpp"

namespace vistf::attention {

/// `dominant`: per recording, the eye with the larger total fixation duration (the eye the
/// tracker followed best; for monocular recordings the recorded eye); ties go to the right
/// eye, the dominant one for about two thirds of people. `both`: fixations of both eyes.
enum class EyeChoice { left, right, both, dominant };
EyeChoice parse_eye_choice(const std::string& text);
/// The trials to take for a stimulus image: those named `stimulus` when it is given, else
/// those showing the image's file name ("img/1001.jpg": "1001.jpg"; no image: all trials).
std::string trial_stimulus(const std::string& stimulus, const std::string& image_path);  ///< throws InvalidParameter "eye"

struct Placement {
    /// Screen position of the stimulus's top-left corner (screen pixels). Unset: centred on
    /// the screen when the recording gives a screen size, else 0.
    std::optional<double> offset_x, offset_y;
    double scale = 1.0;  ///< screen pixels per stimulus pixel
};

struct SelectionOptions {
    EyeChoice eye = EyeChoice::dominant;
    std::string stimulus;  ///< keep trials showing this image (compared by file name); empty: all
    Placement placement;
};

struct FixationPoint {
    int x = 0, y = 0;          ///< stimulus pixel (0-based)
    double duration_ms = 0;
    int participant = 0;       ///< index into SelectedFixations::participants
};

struct FixationCounts {
    std::size_t read = 0, used = 0, dropped = 0;
    void add(bool used_it) { ++read; used_it ? ++used : ++dropped; }
};

struct TrialCounts {
    std::string source, trial, subject, stimulus;
    FixationCounts counts;
};

struct SelectedFixations {
    int width = 0, height = 0;  ///< the stimulus grid
    std::vector<FixationPoint> points;
    std::vector<std::string> participants;
    FixationCounts total;
    std::map<std::string, FixationCounts> per_eye;  ///< "L", "R"; empty when no file records eyes
    std::vector<TrialCounts> per_trial;
    std::map<std::string, std::size_t> dropped_by_reason;  ///< outside_stimulus, other_eye, other_stimulus
    std::vector<std::string> notes;                        ///< e.g. which eye was taken as dominant
};

SelectedFixations select_fixations(const std::vector<io::GazeRecording>& recordings, int width, int height, const SelectionOptions& options);

/// True when the two stimulus names refer to the same file name ("img/1001.jpg" ~ "1001.jpg").
bool same_stimulus(const std::string& a, const std::string& b);

/// Throws InputError naming `stimulus` when no fixation of `fixations` falls on it.
void require_fixations(const SelectedFixations& fixations, const std::string& stimulus);

}  // namespace vistf::attention
