#pragma once
// The attention tab's state, without a window: fixation recordings for a stimulus (an image
// file, e.g. a screenshot of a rendering that was shown to participants, or the 3-D view as it
// is now), the fixation map over it with the AOIs outlined, the attention percentage per AOI
// and Q (eqs. 6.1, 6.2). The analysis is the attention pipeline's (attention_analysis.hpp).
#include <optional>
#include <string>
#include <vector>

#include "compute/attention/attention_analysis.hpp"
#include "compute/attention/image_files.hpp"
#include "ui/viewer/pixels.hpp"

namespace vistf::viewer {

inline const char* const kEyeChoices[] = {"dominant", "left", "right", "both"};

struct AttentionView {
    std::vector<std::string> fixation_files;
    std::string new_file;      ///< the path typed in the panel, added by its button
    std::string image_path;    ///< the stimulus shown; empty: the 3-D view as it is now
    std::string aoi_path;      ///< optional
    std::string stimulus;      ///< the trials' name for the stimulus; empty: the image's file name
    std::string stimulus_msg;  ///< ASC message naming a trial's stimulus
    int eye = 0;               ///< index into kEyeChoices
    double cutoff = 8;
    bool duration_weighting = false;
    bool show = true;          ///< the overlay replaces the 3-D view
    std::optional<attention::AttentionResult> result;
    std::string stimulus_name; ///< what the result was selected for
    Pixels overlay;            ///< the fixation map over the stimulus, AOIs outlined
};

attention::AttentionParams attention_params(const AttentionView& v, const std::string& stimulus_name);

/// What the analysis of one stimulus gives the tab: the result and its overlay.
struct AttentionAnalysis {
    attention::AttentionResult result;
    Pixels overlay;             ///< the fixation map over the stimulus, AOIs outlined
    std::string stimulus_name;  ///< what the result was selected for
};

/// Runs the analysis on `stimulus` (named `name` for the trials) and draws the overlay; reads
/// nothing else, so it runs on a worker thread. Throws what the pipeline throws.
AttentionAnalysis analyse(const attention::RgbImage& stimulus, const attention::AttentionParams& params, const std::string& name,
                          const Progress& progress = Progress::none());
/// The view shows `a` from now on.
void show(AttentionView& v, AttentionAnalysis a);
/// Forgets the result (new files, or another volume).
void clear_result(AttentionView& v);

/// The fixation map on the cold-to-hot scale over the stimulus, each AOI's outline in white.
Pixels attention_picture(const attention::RgbImage& stimulus, const attention::Map& map, const std::vector<attention::Aoi>& aois);
/// "Q 0.412: tumour 35.2 %, vessel 6.1 %, outside 58.7 % (141 fixations, 15 participants)"
std::string attention_summary(const AttentionView& v);

attention::RgbImage rgb_of(const Pixels& p);
/// `p` scaled to fit w x h (aspect kept, centred, nearest neighbour), on black.
Pixels fit_into(const Pixels& p, std::uint32_t w, std::uint32_t h);

}  // namespace vistf::viewer
