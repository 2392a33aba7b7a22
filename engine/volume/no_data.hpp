#pragma once
// Voxels without data: NaN or infinite values of float volumes (FSL, SPM and ANTs write NaN
// outside a brain mask after resampling). They are kept as read, and left out everywhere:
// the value range, statistics, histograms, visibility and features see only finite voxels,
// and the renderer draws a sample whose nearest voxel has no data fully transparent.
//
// Next to a hole, interpolation and gradients must not be poisoned: the device textures hold
// each no-data voxel as the mean of its finite 26-neighbours (filled_values), so a trilinear
// sample at the rim reads values like the rim's, and gradients use one-sided differences
// across the hole's border, as they do at the volume's border (render_inputs.cpp).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/volume/volume.hpp"

namespace vistf {

/// Voxels that are NaN or infinite (0 for integer volumes).
std::size_t count_no_data(const Volume& v);

/// 1 per voxel without data, 0 elsewhere; empty when every voxel holds data.
std::vector<std::uint8_t> no_data_mask(const Volume& v);

/// The values as float, each no-data voxel (mask[i] != 0) replaced by the mean of its finite
/// 26-neighbours, or, where it has none, by the finite minimum. An empty mask: the values.
std::vector<float> filled_values(const Volume& v, const std::vector<std::uint8_t>& mask);

}  // namespace vistf
