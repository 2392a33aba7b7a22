#pragma once
// The pictures of a normalized cut that `vistf ncut` writes (and the Python module returns):
// the segments in colour with their boundaries dark, and the input map in grey with the
// boundaries between segments in red. Both are width x height RGBA8, row 0 first, opaque.
#include <array>
#include <cstdint>
#include <vector>

#include "engine/io/map_io.hpp"

namespace vistf {

/// Label `label`'s colour in [0, 1]: golden-angle hues, so neighbouring labels differ clearly.
std::array<float, 3> ncut_label_colour(int label);

/// Each segment in its colour, a pixel whose right or lower neighbour is another segment
/// dark, left-out pixels (label -1) black.
std::vector<std::uint8_t> ncut_label_rgba(int width, int height, const std::vector<int>& labels);

/// `map` in grey (its finite range stretched to black..white) with every boundary between two
/// segments in red, closed on all four sides: where the cut fell on what was cut.
std::vector<std::uint8_t> ncut_overlay_rgba(const io::Map2D& map, const std::vector<int>& labels);

}  // namespace vistf
