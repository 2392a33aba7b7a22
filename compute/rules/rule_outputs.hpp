#pragma once
// What `vistf rules learn|apply` write beside their results, one definition for every front end:
// the refined target as a volume, and the pictures (learn's labelled slices and fitness curves,
// apply's refinement steps), each labelled so that it reads without the code.
#include <string>
#include <utility>
#include <vector>

#include "compute/rules/rule_tf.hpp"
#include "engine/render/render_inputs.hpp"
#include "engine/volume/volume.hpp"

namespace vistf {

/// The refined target on the input's grid and placed where the input is: uint8, n_fs inside
/// the target and 0 elsewhere (what `rules apply -o TARGET.nii.gz` writes).
Volume target_volume(const Volume& input, const ApplyResult& result);

/// The pictures `rules learn` writes beside RULES.json, each with the suffix that replaces its
/// ".json": "_slices.png" (each labelled slice in grey with the target outlined in red, titled
/// "slice K") and "_fitness.png" (the GA's best and mean fitness, eq. 5.2, per generation).
std::vector<std::pair<std::string, RgbaImage>> learn_pictures(const Volume& volume, const SliceLabels& labels, const LearnResult& result);

/// The pictures `rules apply` writes beside TARGET.nii.gz, each with the suffix that replaces
/// its extension: "_refinement.png", the refinement steps (n_fs, thresholded, the 2-D selection,
/// refined) on one heat scale, on the middle labelled slice (`labels` may be null), else on the
/// slice through the middle of the target along the template's axis.
std::vector<std::pair<std::string, RgbaImage>> apply_pictures(const Volume& volume, const ApplyResult& result, const SliceLabels* labels,
                                                              const RuleTemplate& rules);

}  // namespace vistf
