#pragma once
// The rule-enhanced TF's pictures: a labelled slice with the target's outline, the refinement
// steps on one slice, side by side. Slices are drawn in the orientation slice_labels.hpp gives
// PNG masks (so a user can paint a mask over one).
#include <cstdint>
#include <vector>

#include "compute/rules/slice_labels.hpp"
#include "engine/render/render_inputs.hpp"

namespace vistf {

/// The slice's values in grey (the volume's [lo, hi]) with the outline of `mask` in `rgb`.
RgbaImage slice_with_outline(const std::vector<float>& values, const std::array<std::size_t, 3>& dims, int axis, std::size_t slice, float lo, float hi,
                             const std::vector<std::uint8_t>& mask, std::array<float, 3> rgb);
/// Rule counts of one slice as a heat map (0 black, `max_count` white-hot).
RgbaImage slice_counts(const std::vector<std::uint8_t>& counts, const std::array<std::size_t, 3>& dims, int axis, std::size_t slice, int max_count);

}  // namespace vistf
