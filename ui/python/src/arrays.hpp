#pragma once
// numpy arrays to and from vistf's data, each in one documented axis order:
//   a volume is (z, y, x), x fastest, as SimpleITK's GetArrayFromImage gives it;
//   an image is (height, width, 4) RGBA uint8, the top row first.
#include <array>
#include <memory>
#include <optional>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "engine/render/render_inputs.hpp"
#include "engine/volume/volume.hpp"

namespace vistf::python {

/// A copy of `array` (3-D; u8, i8, u16, i16, u32, i32, f32 or f64) as a Volume with `spacing`
/// (x, y, z in mm), and, optionally, `origin` (RAS+ mm of voxel 0) and `direction` (3 x 3,
/// column j the RAS+ direction of grid axis j). Throws ValueError naming the argument.
Volume volume_from_array(const pybind11::array& array, const std::array<double, 3>& spacing, const std::optional<std::array<double, 3>>& origin,
                         const std::optional<pybind11::array>& direction);

/// A read-only (z, y, x) view of `volume`'s voxels that keeps `owner` alive.
pybind11::array volume_view(const Volume& volume, pybind11::handle owner);

/// `image` as (height, width, 4) uint8, converted once and owned by the array (no other copy).
pybind11::array image_array(const RgbaImage& image);

/// A (height, width, 4) uint8 array back into an RgbaImage (values / 255); ValueError naming
/// `argument` for another shape or type.
RgbaImage image_from_array(const pybind11::array& array, const char* argument);

}  // namespace vistf::python
