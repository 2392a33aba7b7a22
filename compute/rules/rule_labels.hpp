#pragma once
// The labels `rules learn|apply` take (--labels, --slices, --axis, --target-label), for every
// front end: PNG masks of a few slices, or a label volume on the volume's grid whose target
// gives the labelled slices (three through it unless they are named) and the ground truth the
// result is scored against.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "compute/rules/slice_labels.hpp"
#include "engine/volume/volume.hpp"

namespace vistf {

/// Whether --labels names PNG masks ("a.png,b.png") rather than a label volume.
bool is_png_list(const std::string& labels);

struct LabelSource {
    std::vector<std::filesystem::path> pngs;  ///< masks, one per slice; else `mask`
    const Volume* mask = nullptr;             ///< a label volume on the volume's grid
    std::string name;                         ///< as messages and the template's provenance name them
    std::optional<std::vector<std::size_t>> slices;
    int axis = 2;
    std::optional<double> target_label;
};

struct RuleLabels {
    SliceLabels slices;
    std::optional<std::vector<std::uint8_t>> truth;  ///< the label volume's target, 1 per voxel; none for masks
    std::string name;
};

/// Throws OptionError when masks come without {slices} or with {target-label}, InputError
/// (naming the labels) when the label volume's grid is not the volume's or a slice holds no
/// target.
RuleLabels rule_labels(const Volume& volume, const LabelSource& source);

}  // namespace vistf
