#pragma once
// Refinement of the rule counts n_fs (Wang, Algorithm 2) into one connected target:
//   1. threshold   n_fs <- 0 where n_fs < t (thesis: t = round(mean n_fs over the labelled
//                  target voxels));
//   2. 2-D         per slice (normal to the labelled axis), the 4-connected components of
//                  n_fs > 0 weighted by their sum of n_fs; the n_sel2D heaviest are kept;
//   3. 3-D         the 6-connected component with the largest overlap with the labelled target
//                  (without labels: the largest) is the result.
// n_sel2D, thesis: 1, 2, ... until the chosen component's size is unchanged three times in a
// row (keep that n), or more than doubles from one n to the next (keep the n before the jump),
// or the cap is reached.
// learned (`--refine learned`): t and n_sel2D that maximise Dice against the labels on the
// labelled slices only: first t (each value 1..max with every 2-D component kept), then n_sel2D
// 1..cap or all at that t (ties go to the lower t and to fewer components).
// from_template (`--refine template`, the default of `rules apply`): t and n_sel2D as they
// were learned with the template (RuleTemplate::refinement), with or without labels.
#include <cstdint>
#include <optional>
#include <vector>

#include "compute/rules/slice_labels.hpp"

namespace vistf {

enum class RefineMode { from_template, thesis, learned };

struct RefineParams {
    RefineMode mode = RefineMode::thesis;
    int max_sel2d = 30;                 ///< the cap of n_sel2D, 1..1000
    std::optional<int> threshold;       ///< from_template, and thesis mode without labels: t from the template
    std::optional<int> sel2d;           ///< from_template: n_sel2D from the template
    int axis = 2;                       ///< without labels: the slices the 2-D step works on
};

struct RefineResult {
    int threshold = 0;                  ///< t
    int sel2d = 0;                      ///< n_sel2D (0: every 2-D component kept)
    std::vector<std::size_t> sel2d_trace;  ///< thesis: the chosen component's size for n = 1, 2, ...
    std::vector<std::uint8_t> thresholded; ///< n_fs after step 1
    std::vector<std::uint8_t> selected2d;  ///< after step 2
    std::vector<std::uint8_t> refined;     ///< after step 3: n_fs inside the target, 0 outside
    double labelled_dice = 0;           ///< Dice on the labelled slices (with labels)
};

/// Per voxel with counts > 0: the rank (0 = heaviest) of its 4-connected 2-D component among
/// those of its slice; UINT32_MAX elsewhere.
std::vector<std::uint32_t> slice_component_ranks(const std::vector<std::uint8_t>& counts, const std::array<std::size_t, 3>& dims, int axis);
/// The 6-connected component of `mask` with the largest overlap with `target` (ties and no
/// overlap: the largest); `target` empty: the largest. Returns its voxels as a 0/1 mask.
std::vector<std::uint8_t> pick_component(const std::vector<std::uint8_t>& mask, const std::array<std::size_t, 3>& dims, const std::vector<std::uint8_t>& target);

/// As the CLI names them: "template", "thesis", "learned".
const char* refine_mode_name(RefineMode mode);
/// "template", "thesis" or "learned"; throws OptionError naming {refine}.
RefineMode parse_refine_mode(const std::string& name);

/// `labels` may be null (a template on a new volume): then params.threshold is required and
/// the largest component is kept; from_template needs params.threshold and params.sel2d.
/// `background` marks voxels that are never target.
RefineResult refine_counts(const std::vector<std::uint8_t>& counts, const std::array<std::size_t, 3>& dims, const SliceLabels* labels,
                           const std::vector<std::uint8_t>& background, const RefineParams& params);

struct Agreement {
    double dice = 0, precision = 0, recall = 0;
    std::size_t predicted = 0, truth = 0, overlap = 0;
};
/// Over all voxels where `where` is empty or 1.
Agreement agreement(const std::vector<std::uint8_t>& predicted, const std::vector<std::uint8_t>& truth, const std::vector<std::uint8_t>& where = {});

}  // namespace vistf
