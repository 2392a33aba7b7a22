#pragma once
// One parser per volume format. Each takes the file's bytes (so fuzz targets can drive it
// without a file system) plus, for formats with detached payloads, a loader that fetches
// a file named in the header relative to it. Each returns a whole Volume or throws an
// InputError naming the file and the problem: never a partial volume.
#include <filesystem>
#include <functional>
#include <string_view>
#include <optional>
#include <string>

#include "engine/io/bytes.hpp"
#include "engine/volume/volume.hpp"

namespace vistf::io {

// Decompression and DICOM decoding report to `progress` and stop when it is cancelled.

/// Fetches a file named inside a header (relative to the header's folder).
using DataFileLoader = std::function<Bytes(const std::string& name)>;

/// Layout of a headerless raw file, given on the command line.
struct RawLayout {
    std::array<std::int64_t, 3> dims{0, 0, 0};
    ScalarType type = ScalarType::u8;
    std::array<double, 3> spacing{1, 1, 1};
    bool big_endian = false;
    std::size_t header_bytes = 0;  ///< bytes to skip before the voxels
};

/// `frame`: of a 4-D file, the volume to read (InvalidParameter "frame" when out of range).
Volume read_nifti(ByteView file, const std::string& name, const DataFileLoader& load, const Progress& progress = Progress::none(),
                  std::int64_t frame = 0);
/// `frame`: of a 4-D file, the volume to read (frame_axis_of in nrrd_reader.cpp says which axis).
Volume read_nrrd(ByteView file, const std::string& name, const DataFileLoader& load, const Progress& progress = Progress::none(), std::int64_t frame = 0);
/// `frame`: of an NDims = 4 file, the volume to read (the last axis).
Volume read_metaimage(ByteView file, const std::string& name, const DataFileLoader& load, const Progress& progress = Progress::none(), std::int64_t frame = 0);
Volume read_vti(ByteView file, const std::string& name);
Volume read_slc(ByteView file, const std::string& name);
/// FreeSurfer .mgh, or .mgz (gzip'd); the first frame of a multi-frame file.
Volume read_mgh(ByteView file, const std::string& name, const Progress& progress = Progress::none(), std::int64_t frame = 0);
Volume read_raw(ByteView file, const std::string& name, const RawLayout& layout);
/// A DICOM series: every file of `folder` (or one file) via GDCM, one series only, slices
/// sorted by image position along the slice normal, rescale slope/intercept applied.
/// `frame`: of a series whose positions each hold several slices (a 4-D series), the volume.
/// GDCM decodes in a child process; what it writes to stderr (its errors, assertions) is
/// captured and handed to `decoder_log` when given, else dropped.
Volume read_dicom(const std::filesystem::path& folder_or_file, const Progress& progress = Progress::none(), std::int64_t frame = 0,
                  const std::function<void(std::string_view)>& decoder_log = {});

/// Expands a detached-file pattern like "slice.%03d" for index i (NRRD / MetaImage).
std::string expand_file_pattern(const std::string& pattern, long long i, const std::string& name);
/// The file names of "pattern min max step" (NRRD "data file", MetaImage ElementDataFile);
/// throws InputError quoting `spec` when the range is malformed or absurdly long.
std::vector<std::string> expand_file_range(const std::string& pattern, std::string_view lo, std::string_view hi, std::string_view step,
                                           const std::string& spec, const std::string& name);

}  // namespace vistf::io
