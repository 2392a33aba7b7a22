#pragma once
// Local frequency distributions of the rule-enhanced TF (Wang, Chapter 5). For a voxel and an
// attribute, the fraction of its neighbourhood (default 11 x 11 in the slice, 1 across; the part
// inside the volume) whose value bin is b, for each of the n_v value bins. A (attribute, bin)
// pair is a "group"; its fraction falls in one of n_f equal frequency intervals,
//   interval = min(n_f - 1, floor(count x n_f / total))   (exact integer arithmetic),
// so a voxel satisfies exactly one rule (attribute, bin, interval) per group.
//   signatures   per listed voxel, the interval of every group (what learning needs);
//   rule counts  per voxel, n_fs = how many selected rules it satisfies, the selection given as
//                one bit mask of intervals per group (what applying needs).
// GPU kernel: shaders/local_frequency.comp; the *_reference functions are its C++ twins and
// agree exactly (integers throughout).
#include <array>
#include <cstdint>
#include <vector>

#include "compute/rules/rule_params.hpp"
#include "engine/gpu/context.hpp"
#include "engine/util/progress.hpp"

namespace vistf {


/// attribute_bins' output: per voxel, attribute c's value bin in byte c.
struct BinnedVolume {
    std::array<std::size_t, 3> dims{};
    int attributes = 0;
    const std::vector<std::uint32_t>* bins = nullptr;
};


/// `voxels`: linear indices, ascending.
Signatures local_signatures_reference(const BinnedVolume& v, const std::vector<std::uint32_t>& voxels, const FrequencyParams& params);
Signatures local_signatures_gpu(const gpu::Context& ctx, const BinnedVolume& v, const std::vector<std::uint32_t>& voxels, const FrequencyParams& params,
                                const Progress& progress = Progress::none());

/// masks[group] bit f: rule (group, interval f) is selected. One count per voxel, computed
/// where `where` is 1 (0 elsewhere; null or empty: everywhere).
std::vector<std::uint8_t> rule_counts_reference(const BinnedVolume& v, const std::vector<std::uint32_t>& masks, const FrequencyParams& params,
                                                const std::vector<std::uint8_t>* where = nullptr);
/// Reports "rule counts" per slab; checks cancellation between slabs.
std::vector<std::uint8_t> rule_counts_gpu(const gpu::Context& ctx, const BinnedVolume& v, const std::vector<std::uint32_t>& masks,
                                          const FrequencyParams& params, const Progress& progress = Progress::none(),
                                          const std::vector<std::uint8_t>* where = nullptr);

}  // namespace vistf
