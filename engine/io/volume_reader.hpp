#pragma once
// Reads a volume from any supported format, chosen by the file's first bytes (magic numbers,
// header sizes; inside gzip too), or by its extension where they announce none. A folder is
// read as a DICOM series; a DICOMDIR (or a folder holding one) as the series it lists.
#include <filesystem>
#include <functional>
#include <optional>
#include <string_view>

#include "engine/io/readers.hpp"
#include "engine/volume/volume.hpp"

namespace vistf::io {

struct ReadOptions {
    /// Layout for headerless raw files (`--dims --type --spacing --endian`); when set, the
    /// file is read as raw whatever its extension.
    std::optional<RawLayout> raw;
    /// Where decompression and DICOM decoding report; polled for cancellation.
    const Progress* progress = nullptr;
    /// Of a 4-D file (NIfTI, MGH), the volume to read (`--frame`); other formats hold one.
    std::int64_t frame = 0;
    /// Of a DICOMDIR (`--series`), the series to read: "N" (1-based, as `vistf info` lists them)
    /// or its Series Instance UID; "" reads its only series. Other inputs take none.
    std::string series;
    /// Receives what the DICOM decoder (GDCM) wrote to stderr; unset: it is dropped.
    std::function<void(std::string_view)> decoder_log;
};

/// Throws InputError naming the path on any problem; never returns a partial volume.
Volume read_volume(const std::filesystem::path& path, const ReadOptions& options = {});

/// The format its name suggests ("nifti", "mgh", "nrrd", "metaimage", "vti", "slc", "dicom"),
/// or "". read_volume goes by the file's first bytes first and by the name only where
/// they announce no format.
std::string format_from_extension(const std::filesystem::path& path);

}  // namespace vistf::io
