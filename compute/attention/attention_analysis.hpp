#pragma once
// Attention on one stimulus (thesis section 6.1) as one call for every front end:
//   read the fixation files -> keep the fixations on the stimulus (eye, trials, placement)
//   -> the fixation map -> with an AOI file, the attention percentage per AOI and Q.
// The command line's `attention fixmap` and `attention aoi` and the viewer's attention tab
// call this; none re-assembles it.
#include <optional>
#include <string>
#include <vector>

#include "compute/attention/aoi.hpp"
#include "compute/attention/fixation_map.hpp"
#include "compute/attention/fixation_selection.hpp"
#include "engine/io/gaze_recording.hpp"
#include "engine/util/progress.hpp"

namespace vistf::attention {

struct AttentionParams {
    std::vector<std::string> fixation_files;  ///< EyeLink ASC (plain or gzip'd) or CSV lists
    std::string stimulus_msg;                 ///< ASC message naming a trial's stimulus; empty: none
    bool zero_based = false;                  ///< CSV positions are 0-based
    SelectionOptions selection;               ///< its stimulus: the trials' name for this stimulus
    FixationWeighting weighting = FixationWeighting::participants;
    double cutoff_cycles = 8.0;               ///< Gaussian low-pass, cycles per image
    std::string aoi_file;                     ///< empty: no AOIs and no Q
};

/// Throws InvalidParameter naming the first parameter out of range, UsageError without files.
void validate(const AttentionParams& params);

struct AttentionResult {
    std::vector<io::GazeRecording> recordings;  ///< as read, with their warnings
    SelectedFixations fixations;                ///< on the stimulus's grid
    Map map;                                    ///< normalised fixation map
    std::vector<Aoi> aois;                      ///< empty without an AOI file
    std::optional<AttentionQuality> quality;    ///< with AOIs
};

/// Reads each file as read_gaze_file does (the kind told by content).
std::vector<io::GazeRecording> read_fixation_files(const std::vector<std::string>& files, const std::string& stimulus_msg, bool zero_based);

/// "fixations on NAME: 420 read, 410 used, 10 dropped (10 outside_stimulus); 15 participants"
std::string fixation_summary(const SelectedFixations& fixations, const std::string& stimulus);

/// The analysis on a width x height stimulus. Reports "fixations", "fixation map" and "aoi";
/// throws InputError as require_fixations does when no fixation falls on the stimulus.
AttentionResult analyse_attention(int width, int height, const AttentionParams& params, const Progress& progress = Progress::none());

}  // namespace vistf::attention
