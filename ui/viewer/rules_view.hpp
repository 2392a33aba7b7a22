#pragma once
// The rules tab's state, without a window: the target painted with a brush on a few slices
// (normal to one axis), the rules learned from them or loaded from a template, the target they
// find (n_fs per voxel after refinement) and the enhancement of eq. 5.3,
// o_e = o_d (1 + k log(n_fs + 1)), with the surroundings at `context`.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "compute/rules/rule_tf.hpp"
#include "ui/viewer/pixels.hpp"
#include "ui/viewer/slice_fit.hpp"

namespace vistf::viewer {

struct RulesView {
    std::array<std::size_t, 3> dims{0, 0, 0};
    int axis = 2;                       ///< the labelled slices are normal to it (2: axial)
    std::vector<std::uint8_t> target;   ///< per voxel: 1 where painted as target
    std::vector<std::size_t> slices;    ///< the slices painted on, ascending
    double brush = 3;                   ///< radius in voxels
    bool erase = false;
    int seed = 0;                       ///< of the GA
    double k = 1, context = 0.25;
    bool active = false;                ///< the 3-D view shows the enhanced opacity
    std::string template_path;
    std::optional<RuleTemplate> rules;  ///< learned or loaded
    std::vector<double> fitness_curve;  ///< best fitness per generation of the last learning
    double learning_dice = 0;
    std::vector<std::uint8_t> found;    ///< n_fs of the target the rules find, 0 elsewhere
    std::size_t found_voxels = 0;
    std::vector<std::string> warnings;  ///< of the last apply: a template that fits the volume poorly
};

/// Starts over on a volume of `dims`: nothing painted, no rules.
void begin_rules(RulesView& v, const std::array<std::size_t, 3>& dims);
/// Another axis: the painting starts over (labelled slices are normal to one axis).
void set_axis(RulesView& v, int axis);
/// Paints (or, with `erase`, clears) the brush's disc at continuous (column, row) of slice `k`.
void paint(RulesView& v, std::size_t k, double column, double row);
/// The painted slices as the learner's labels; throws UsageError when nothing is painted.
SliceLabels painted_labels(const RulesView& v);
/// Keeps what applying the rules found.
void set_found(RulesView& v, std::vector<std::uint8_t> refined);
/// Eq. 5.3's factor per voxel for the renderer, at the view's k and context.
std::vector<float> enhancement(const RulesView& v);
/// Tints the painted target red on a slice picture drawn by `fit` (the scene's slice view of
/// slice `k` normal to the view's axis).
void tint_painted(Pixels& picture, const SliceFit& fit, const RulesView& v, std::size_t k);

}  // namespace vistf::viewer
