#pragma once
// The attributes of the rule-enhanced TF (Wang, Chapter 5), per voxel:
//   int   the value;
//   gmag  |g|, central differences over the physical spacing (one-sided at the border);
//   std   standard deviation of the values in a window (default 5 x 5 x 3 voxels in x, y, z,
//         the part inside the volume), population-normalised;
//   size  feature size after Wesarg & Kirschner (2009): along each of the 13 lines through the
//         voxel (the 26-neighbourhood's directions, paired), the chord of the structure it lies
//         in: the run of voxels whose value differs from the centre's by at most `size_tolerance`
//         x (value range), at most `size_steps` steps either way; the chord's physical length is
//         (run length) x (step length), and the size is the shortest chord over the 13 lines
//         (the structure's thickness at the voxel).
// GPU kernel: shaders/rule_attributes.comp; rule_attributes_reference is its C++ twin.
// Each attribute is then normalised to [0, 1] and cut into n_v equal value bins:
//   int   over the volume's [min, max];
//   gmag, std  over [0, 99.5th percentile of the non-background voxels], clipped: the few
//         largest values (the head's outer edge, noise spikes) would squeeze the rest into
//         the first bin;
//   size  over [0, (2 size_steps + 1) x the smallest spacing], the longest possible chord.
// The scaling is recomputed on every volume, so a template learned on one scan applies to
// another of the same modality whose units differ.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "compute/rules/rule_params.hpp"
#include "engine/gpu/context.hpp"
#include "engine/util/progress.hpp"
#include "engine/volume/volume.hpp"

namespace vistf {


/// Raw attributes of every voxel: values[voxel * columns + c] is attribute params.attributes[c].
struct AttributeVolume {
    std::array<std::size_t, 3> dims{};
    int columns = 0;
    std::vector<float> values;
};

/// `values` are the volume's values as floats (background.hpp's voxel_values). The feature
/// size, the costly one, is computed only where `size_where` is 1 (0 elsewhere); null or
/// empty: everywhere.
AttributeVolume rule_attributes_reference(const Volume& v, const std::vector<float>& values, const AttributeParams& params,
                                          const std::vector<std::uint8_t>* size_where = nullptr);
/// Reports "attributes" per slab; checks cancellation between slabs.
AttributeVolume rule_attributes_gpu(const gpu::Context& ctx, const Volume& v, const std::vector<float>& values, const AttributeParams& params,
                                    const Progress& progress = Progress::none(), const std::vector<std::uint8_t>* size_where = nullptr);

/// Bit r of the result: mask[first + r] (all set for a null or empty mask); the kernels' voxel masks.
std::vector<std::uint32_t> voxel_bits(const std::vector<std::uint8_t>* mask, std::size_t first, std::size_t count);

/// How one attribute maps to [0, 1]: clamp((a - lo) / (hi - lo), 0, 1).
struct AttributeScale {
    double lo = 0, hi = 1;
};
/// The scales of the rules above; `background` marks voxels left out of the percentiles (may be empty).
std::vector<AttributeScale> fit_attribute_scales(const Volume& v, const AttributeVolume& a, const AttributeParams& params,
                                                 const std::vector<std::uint8_t>& background);

/// Per voxel, the value bin (0..bins-1) of each attribute, attribute c in byte c.
std::vector<std::uint32_t> attribute_bins(const AttributeVolume& a, const std::vector<AttributeScale>& scales, int bins);

}  // namespace vistf
