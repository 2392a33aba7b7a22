#pragma once
// What MINC 1 (netCDF, minc1_reader.cpp) and MINC 2 (HDF5, minc2_reader.cpp) files share once
// parsed: the image variable's dimensions with their attributes, its raw values and the
// image-min / image-max variables that scale them. minc_reader.cpp turns that into a
// Volume the way nibabel's minc1.py does (its affine, zooms and _normalize).
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/io/bytes.hpp"
#include "engine/volume/volume.hpp"

namespace vistf::io {

struct MincDimension {
    std::string name;  ///< "xspace", "yspace", "zspace", "time", ...
    std::int64_t length = 0;
    std::optional<double> step, start;
    std::optional<std::array<double, 3>> direction_cosines;
    bool irregular = false;  ///< spacing = "irregular": refused, as nibabel does
};

struct MincImage {
    std::vector<MincDimension> dims;  ///< of the image variable, slowest first (C order)
    ScalarType type = ScalarType::u8;
    bool big_endian = false;  ///< of `data`
    Bytes data;  ///< the voxels of the one frame asked for (a 3-D file: all of them)
    std::optional<std::array<double, 2>> valid_range;  ///< valid_range, or MINC 1's valid_min / valid_max
    bool has_min_max = false;                          ///< image-min and image-max present
    std::vector<std::string> min_dims, max_dims;       ///< their dimensions (slowest first)
    std::vector<double> image_min, image_max;          ///< their values, C order
};

/// The frames of `dims`: the product of the non-spatial dimensions, which must all come
/// before the three spatial ones (x, y, zspace). Throws InputError naming `name`.
std::int64_t minc_frames(const std::vector<MincDimension>& dims, const std::string& name);

/// The volume `frame` of the file, whose voxels `image.data` holds: scaled to real values by
/// image-min / image-max over the valid range (integer types), oriented by the dimensions'
/// direction cosines and steps. InputError naming `name`; InvalidParameter "frame".
Volume minc_volume(MincImage image, std::int64_t frame, const std::string& format, const std::string& name);

}  // namespace vistf::io
