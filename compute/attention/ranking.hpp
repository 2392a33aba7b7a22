#pragma once
// Ranking visualizations by the attention they draw to their areas of interest (Wang,
// Chapter 6) as one call for every front end: per image, the fixations recorded on it
// (matched by file name), its fixation map, the attention percentage in each AOI and the
// quality Q (eq. 6.2); then the images ranked by Q.
#include <string>
#include <vector>

#include "compute/attention/aoi.hpp"
#include "compute/attention/fixation_map.hpp"
#include "compute/attention/fixation_selection.hpp"
#include "compute/attention/image_files.hpp"
#include "engine/io/gaze_recording.hpp"
#include "engine/util/progress.hpp"

namespace vistf::attention {

struct RankingParams {
    SelectionOptions selection;  ///< its stimulus is set per image (none may be given)
    std::string stimulus_msg;    ///< the ASC message that named the trials' images, if one was given
    FixationWeighting weighting = FixationWeighting::participants;
    double cutoff = 8.0;  ///< the MIT blur's cut-off, cycles per image
};

struct RankedImage {
    std::string path;
    RgbImage stimulus;
    SelectedFixations fixations;
    Map fixation_map;
};

struct Ranking {
    std::vector<RankedImage> images;          ///< in input order
    std::vector<RankedVisualization> rows;    ///< best first, ranks assigned
};

/// Throws InputError naming the image when no fixation falls on it. Reports the stage
/// "attention" per image and stops between images when cancelled.
/// Throws OptionError for a stimulus (each image takes its own trials); rank_visualizations
/// calls it too, and front ends call it before they read any file.
void validate(const RankingParams& params);

Ranking rank_visualizations(const std::vector<io::GazeRecording>& recordings, const std::vector<std::string>& image_paths,
                            const std::vector<Aoi>& aois, const RankingParams& params, const Progress& progress = Progress::none());

}  // namespace vistf::attention
