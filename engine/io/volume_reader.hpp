#pragma once
// Reads a volume from any supported format, chosen by extension (or, failing that, by the
// file's magic bytes). A folder is read as a DICOM series.
#include <filesystem>
#include <optional>

#include "engine/io/readers.hpp"
#include "engine/volume/volume.hpp"

namespace vistf::io {

struct ReadOptions {
    /// Layout for headerless raw files (`--dims --type --spacing --endian`); when set, the
    /// file is read as raw whatever its extension.
    std::optional<RawLayout> raw;
    /// Where decompression and DICOM decoding report; polled for cancellation.
    const Progress* progress = nullptr;
};

/// Throws InputError naming the path on any problem; never returns a partial volume.
Volume read_volume(const std::filesystem::path& path, const ReadOptions& options = {});

/// The format read_volume would use for `path` ("nifti", "nrrd", "metaimage", "vti", "slc",
/// "dicom", "raw"), or an empty string when unknown.
std::string detect_format(const std::filesystem::path& path, const ReadOptions& options = {});

}  // namespace vistf::io
