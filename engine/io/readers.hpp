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
/// Philips PAR/REC (versions 4, 4.1, 4.2): `file` is the PAR header; `load` fetches the REC
/// beside it (NAME.REC, else NAME.rec). Values as nibabel's default ("dv": rescale slope and
/// intercept per image); orientation from the angulation and slice orientation, as nibabel.
/// `frame`: of several dynamics, echoes or image types, the volume (in PAR line order).
Volume read_parrec(ByteView file, const std::string& name, const DataFileLoader& load, const Progress& progress = Progress::none(),
                   std::int64_t frame = 0);
/// MINC 1 (netCDF classic): image-min / image-max scaling, direction cosines as nibabel.
/// `frame`: of a file with leading non-spatial dimensions (time), the volume.
Volume read_minc1(ByteView file, const std::string& name, std::int64_t frame = 0);
/// MINC 2 (HDF5, read from the bytes in memory by libhdf5 in a forked child: HDF5 is not
/// safe on malformed files); otherwise as read_minc1.
Volume read_minc2(ByteView file, const std::string& name, std::int64_t frame = 0);
/// A DICOM series: every file of `folder` (or one file) via GDCM, one series only, slices
/// sorted by image position along the slice normal, rescale slope/intercept applied.
/// `frame`: of a series whose positions each hold several slices (a 4-D series), the volume.
/// GDCM decodes in a child process; what it writes to stderr (its errors, assertions) is
/// captured and handed to `decoder_log` when given, else dropped.
/// An RT dose is a multi-frame grid: Dose Grid Scaling applies (values in Dose Units, Gy or
/// relative) and the Grid Frame Offset Vector gives the frames' spacing (its median step,
/// frames reversed when it decreases); a single-frame dose is one plane.
Volume read_dicom(const std::filesystem::path& folder_or_file, const Progress& progress = Progress::none(), std::int64_t frame = 0,
                  const std::function<void(std::string_view)>& decoder_log = {});
/// As read_dicom, of the given files (a series a DICOMDIR lists); `name` names it in messages
/// and becomes the volume's source.
Volume read_dicom_files(const std::string& name, const std::vector<std::string>& files, const Progress& progress = Progress::none(),
                        std::int64_t frame = 0, const std::function<void(std::string_view)>& decoder_log = {});

/// Expands a detached-file pattern like "slice.%03d" for index i (NRRD / MetaImage).
std::string expand_file_pattern(const std::string& pattern, long long i, const std::string& name);
/// The file names of "pattern min max step" (NRRD "data file", MetaImage ElementDataFile);
/// throws InputError quoting `spec` when the range is malformed or absurdly long.
std::vector<std::string> expand_file_range(const std::string& pattern, std::string_view lo, std::string_view hi, std::string_view step,
                                           const std::string& spec, const std::string& name);

}  // namespace vistf::io
