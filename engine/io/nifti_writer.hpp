#pragma once
// A NIfTI-1 single file (.nii, or gzip'd .nii.gz) of a volume vistf made (rule counts, labels):
// the grid, the spacing in mm (pixdim), the placement when the volume has an orientation
// (Volume::patient_axes, with Volume::origin, else 0) as an sform and, where the axes are
// orthonormal, the same as a qform, the data in native little-endian order.
#include <filesystem>

#include "engine/volume/volume.hpp"

namespace vistf::io {

/// Writes atomically; throws vistf::Error naming the path on failure.
void write_nifti(const std::filesystem::path& path, const Volume& v);

}  // namespace vistf::io
