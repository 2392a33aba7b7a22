#pragma once
// What the user labelled: a few slices (normal to one axis) on which every voxel is target or
// not. Target = voxels of the label volume equal to the target value (default: non-zero), or
// the non-zero pixels of one PNG mask per slice. On those slices every other non-background
// voxel is a non-target sample; off them nothing is labelled.
// A PNG mask of slice k has the slice's two in-plane axes as columns and rows, in volume
// order (for z slices: x to the right, y down; for y slices: x, z; for x slices: y, z),
// the orientation vistf's own slice images are written in, so they can be painted on.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/volume/volume.hpp"

namespace vistf {

struct SliceLabels {
    int axis = 2;                      ///< 0 x, 1 y, 2 z
    std::vector<std::size_t> slices;   ///< ascending, distinct
    std::vector<std::uint8_t> target;  ///< per voxel of the volume: 1 = target (read on the slices only)
};

/// `mask` on the volume's grid; throws InputError (naming `name`) when a slice is outside the
/// grid or the slices hold no target voxel.
SliceLabels labels_from_volume(const Volume& mask, int axis, std::vector<std::size_t> slices, std::optional<double> target_value, const std::string& name);
SliceLabels labels_from_pngs(const std::array<std::size_t, 3>& dims, int axis, std::vector<std::size_t> slices,
                             const std::vector<std::filesystem::path>& pngs);

/// The target of a label volume, 1 per voxel: voxels of value `target_value`, or without it
/// every non-zero voxel.
std::vector<std::uint8_t> target_of(const Volume& mask, std::optional<double> target_value);
/// The slice normal to `axis` through the middle of the target's extent along it (the grid's
/// middle slice when there is no target voxel).
std::size_t middle_slice_of(const std::vector<std::uint8_t>& target, const std::array<std::size_t, 3>& dims, int axis);

/// The default labelled slices: three through the target (1 per voxel), at 25%, 50% and 75% of
/// its extent along `axis`; throws InputError naming `name` when there is no target voxel.
std::vector<std::size_t> slices_through_target(const std::vector<std::uint8_t>& target, const std::array<std::size_t, 3>& dims, int axis,
                                               const std::string& name);
/// In-plane sizes of a slice normal to `axis`: {columns, rows}.
std::array<std::size_t, 2> slice_extent(const std::array<std::size_t, 3>& dims, int axis);
/// Linear index of (column, row) on slice `k` normal to `axis`.
std::size_t slice_voxel(const std::array<std::size_t, 3>& dims, int axis, std::size_t k, std::size_t column, std::size_t row);
/// The voxels of the slices, ascending.
std::vector<std::uint32_t> slice_voxels(const std::array<std::size_t, 3>& dims, int axis, const std::vector<std::size_t>& slices);

/// Parses "40,60,80"; throws OptionError naming {slices}.
std::vector<std::size_t> parse_slices(const std::string& text);
/// "x", "y" or "z"; throws OptionError naming {axis}.
int parse_axis(const std::string& text);

}  // namespace vistf
