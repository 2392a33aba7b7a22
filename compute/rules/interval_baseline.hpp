#pragma once
// The simple baseline the rule-enhanced TF is measured against: the single intensity interval
// (over 128 equal bins of the value range) with the best Dice on the labelled slices'
// non-background voxels, thresholded over the whole volume, then the same 3-D component choice
// as the refinement (the component with the largest overlap with the labelled target).
#include <cstdint>
#include <vector>

#include "compute/rules/slice_labels.hpp"

namespace vistf {

struct IntervalBaseline {
    double lo = 0, hi = 0;             ///< the interval [lo, hi) in data units
    double labelled_dice = 0;          ///< on the labelled slices, before the component choice
    std::vector<std::uint8_t> target;  ///< per voxel, after the component choice
};

IntervalBaseline interval_baseline(const std::vector<float>& values, const std::array<std::size_t, 3>& dims, const SliceLabels& labels,
                                   const std::vector<std::uint8_t>& background);

}  // namespace vistf
