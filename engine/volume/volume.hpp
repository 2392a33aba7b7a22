#pragma once
// A scalar volume on a regular grid: the data every reader produces and every method uses.
//
// Conventions: dims are x, y, z as stored (x fastest); voxel (x, y, z) is at linear index
// x + dims.x * (y + dims.y * z). Spacing is the physical voxel size in millimetres, so
// anisotropic voxels keep their proportions. Data is held in native byte order.
#include <array>
#include <optional>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/volume/scalar_type.hpp"

namespace vistf {

struct Volume {
    std::array<std::size_t, 3> dims{0, 0, 0};
    std::array<double, 3> spacing{1, 1, 1};
    ScalarType type = ScalarType::u8;
    std::vector<std::byte> data;  ///< voxel_count() * scalar_size(type) bytes
    std::string source;           ///< file or folder it came from
    std::string format;           ///< reader that produced it ("nifti", "nrrd", ...)
    std::vector<std::string> warnings;  ///< things the reader repaired or ignored
    std::string modality;               ///< DICOM Modality ("CT", "MR", ...) when the file says; else empty
    /// The patient direction of each grid axis (x, y, z) as a unit vector in RAS+ (towards the
    /// patient's right, anterior, superior), from the file's orientation (NIfTI sform or
    /// qform, NRRD space directions in a patient space, DICOM image orientation, MGH direction
    /// cosines, MetaImage TransformMatrix, PAR/REC angulation, MINC direction cosines);
    /// nullopt when the file gives none. Views follow it (engine/render/view_frame.hpp).
    std::optional<std::array<std::array<double, 3>, 3>> patient_axes;
    /// The position in mm, in RAS+ (the frame of patient_axes), of the centre of voxel
    /// (0, 0, 0), from the file's origin (NIfTI sform or qform offset, NRRD space origin,
    /// MetaImage Offset, MGH c_ras, DICOM ImagePositionPatient of the first slice, MINC start
    /// values, PAR/REC off-centre); nullopt when the file gives none, and always without
    /// patient_axes. Voxel (x, y, z) then lies at
    /// origin + sum_i index_i * spacing_i * patient_axes[i]. Code that resamples, crops, flips
    /// or reorders the grid keeps it right or drops it.
    std::optional<std::array<double, 3>> origin;
    std::int64_t frame = 0, frames = 1;  ///< of a 4-D file: the volume read, and how many there are

    std::size_t voxel_count() const { return dims[0] * dims[1] * dims[2]; }
    std::size_t byte_count() const { return voxel_count() * scalar_size(type); }
    std::size_t index(std::size_t x, std::size_t y, std::size_t z) const { return x + dims[0] * (y + dims[1] * z); }
    /// Value of voxel i converted to double (exact for all types but 64-bit).
    double value(std::size_t i) const;
};

/// Calls f(const T* values, count) with the data viewed as its C++ element type.
template <class F>
decltype(auto) visit_voxels(const Volume& v, F&& f) {
    const void* p = v.data.data();
    const std::size_t n = v.voxel_count();
    switch (v.type) {
        case ScalarType::u8: return f(static_cast<const std::uint8_t*>(p), n);
        case ScalarType::i8: return f(static_cast<const std::int8_t*>(p), n);
        case ScalarType::u16: return f(static_cast<const std::uint16_t*>(p), n);
        case ScalarType::i16: return f(static_cast<const std::int16_t*>(p), n);
        case ScalarType::u32: return f(static_cast<const std::uint32_t*>(p), n);
        case ScalarType::i32: return f(static_cast<const std::int32_t*>(p), n);
        case ScalarType::f32: return f(static_cast<const float*>(p), n);
        case ScalarType::f64: return f(static_cast<const double*>(p), n);
    }
    return f(static_cast<const std::uint8_t*>(p), std::size_t{0});
}

struct ValueRange {
    double min = 0;
    double max = 0;
};

/// Minimum and maximum of the finite voxel values (no_data.hpp); {0, 0} when there are none.
ValueRange value_range(const Volume& v);

}  // namespace vistf
