#pragma once
// The rule-enhanced TF (Wang, Chapter 5) as two calls for every front end:
//   learn_rules   background -> attributes (GPU) -> scaling and value bins -> local
//                 distributions of the labelled slices' voxels (GPU) -> candidates -> GA
//                 (host) -> a RuleTemplate;
//   apply_rules   background -> attributes -> bins -> n_fs over the volume (GPU) ->
//                 refinement (Algorithm 2, thesis or learned) -> the target, and with a
//                 label volume Dice/precision/recall of it and of the interval baseline.
// The enhanced opacity (eq. 5.3) is o_e = o_d (1 + k log(n_fs + 1)): enhancement_multiplier
// gives the factor per voxel for the renderer's multiplier hook.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "compute/preprocess/background.hpp"
#include "compute/rules/attributes.hpp"
#include "compute/rules/interval_baseline.hpp"
#include "compute/rules/local_frequency.hpp"
#include "compute/rules/refinement.hpp"
#include "compute/rules/rule_ga.hpp"
#include "compute/rules/rule_template.hpp"
#include "compute/rules/slice_labels.hpp"
#include "compute/rules/template_fit.hpp"
#include "engine/gpu/context.hpp"
#include "engine/util/progress.hpp"
#include "engine/volume/volume.hpp"

namespace vistf {

struct RuleLearnParams {
    BackgroundParams background;
    AttributeParams attributes;
    FrequencyParams frequency;  ///< its axis is the labels' axis
    GaParams ga;
};

/// Checks every part of `params`, and that the attributes' value bins make at most 64 groups
/// (the rules' bit sets); throws InvalidParameter naming the option.
void validate(const RuleLearnParams& params);

/// What learning and applying both compute first.
struct RuleVolume {
    std::vector<float> values;
    Background background;
    std::vector<AttributeScale> scales;
    std::vector<std::uint32_t> bins;  ///< per voxel, attribute c's value bin in byte c
};
/// The feature size is computed at non-background voxels only; it is 0 elsewhere, on every
/// volume alike.
RuleVolume rule_volume(const gpu::Context& ctx, const Volume& volume, const BackgroundParams& background, const AttributeParams& attributes,
                       int value_bins, const Progress& progress, double* attribute_seconds = nullptr);

struct RuleApplyParams {
    RefineParams refine = {.mode = RefineMode::from_template};
    bool baseline = true;  ///< with labels: also the interval baseline
};

/// Checks max_sel2d (1..1000) and that learning the refinement again has labels to learn from
/// (OptionError naming {refine} and {labels}).
void validate(const RuleApplyParams& params, bool labelled);

struct ApplyResult {
    Background background;
    std::vector<std::uint8_t> counts;  ///< n_fs per voxel, before refinement
    RefineMode refine_mode = RefineMode::from_template;  ///< the one that ran (thesis for a template without a learned one)
    RefineResult refinement;           ///< refinement.refined: the target's n_fs, 0 elsewhere
    /// Per attribute, the share of non-background voxels per value bin (template_fit.hpp).
    std::vector<std::vector<double>> attribute_histograms;
    std::optional<TemplateFit> fit;    ///< with a template that has a training profile
    std::vector<std::string> warnings; ///< a poor fit, an old template
    std::optional<Agreement> agreement;           ///< of the target against `truth`
    std::optional<IntervalBaseline> baseline;     ///< with labels
    std::optional<Agreement> baseline_agreement;  ///< with labels and truth
    struct {
        double attributes = 0, evaluation = 0, refinement = 0, baseline = 0, total = 0;
    } timings_s;
};

struct LearnResult {
    RuleTemplate rules;
    Background background;
    std::size_t target_samples = 0, other_samples = 0, candidates = 0;
    GaResult ga;
    Confusion confusion;      ///< of the selected rules on the samples
    double learning_dice = 0; ///< "any selected rule fires" against the labels, on the labelled slices
    /// The rules applied to the whole learning volume with the learned refinement: what
    /// rules.refinement and rules.training were taken from.
    ApplyResult applied;
    struct {
        double background = 0, attributes = 0, distributions = 0, ga = 0, refinement = 0, total = 0;
    } timings_s;
};

/// labels.axis overrides params.frequency.axis. Reports "background", "attributes",
/// "local distributions" and "ga", then the stages of apply_rules with the learned refinement
/// (which the template stores with the learning volume's profile); cancellation is checked
/// between them.
LearnResult learn_rules(const gpu::Context& ctx, const Volume& volume, const SliceLabels& labels, const RuleLearnParams& params,
                        const Progress& progress = Progress::none());

/// `labels` (may be null) are the slices the thesis's threshold and the learned refinement
/// read; `truth` (may be null) is the whole label volume as 0/1 the result is scored against.
/// RefineMode::from_template takes the template's learned refinement; a template without one
/// gets the thesis's, with a warning. With the template's training profile the result says how
/// well the volume fits it (warnings past the bounds of template_fit.hpp).
ApplyResult apply_rules(const gpu::Context& ctx, const Volume& volume, const RuleTemplate& rules, const SliceLabels* labels,
                        const std::vector<std::uint8_t>* truth, const RuleApplyParams& params, const Progress& progress = Progress::none());

struct LearnApplyResult {
    LearnResult learned;
    ApplyResult applied;
};
/// learn_rules on the labelled slices, then apply_rules of what it learned to the whole
/// volume with the same labels (the viewer's "learn" step: the rules and what they find).
/// The template's own refinement without the baseline is what learning applied already.
LearnApplyResult learn_and_apply_rules(const gpu::Context& ctx, const Volume& volume, const SliceLabels& labels, const RuleLearnParams& learn,
                                       const RuleApplyParams& apply, const Progress& progress = Progress::none());

/// Eq. 5.3's factor per voxel: 1 + k log(n_fs + 1) inside the target; `context` outside it
/// (1: eq. 5.3 alone; below 1 the surroundings fade so the target is not hidden behind them).
std::vector<float> enhancement_multiplier(const std::vector<std::uint8_t>& counts, double k, double context = 1.0);

}  // namespace vistf
