#pragma once
// The files a DICOMDIR names: finding them on the disc from their Referenced File IDs, and
// the size of the image each holds, from the first elements of its header.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/io/bytes.hpp"
#include "engine/io/dicom_elements.hpp"

namespace vistf::io::dicomdir {

/// Rows (0028,0010) and Columns (0028,0011): in a file's header, and in an IMAGE record.
constexpr std::uint32_t kRows = dicom::tag(0x0028, 0x0010), kColumns = dicom::tag(0x0028, 0x0011);

/// Up to `max_bytes` from the start of the file at `path`; nullopt when it cannot be opened.
std::optional<Bytes> read_head(const std::filesystem::path& path, std::size_t max_bytes);

/// A file's Number of Frames (0028,0008) counts this many at most (real multi-frame files
/// hold thousands), so that summing a series' frames cannot overflow.
constexpr std::int64_t kMaxFramesPerFile = std::int64_t{1} << 20;

/// What a file's header says of its image; zeros where it does not say or cannot be read.
struct HeaderSize {
    std::int64_t columns = 0, rows = 0;
    std::int64_t frames = 0;         ///< Number of Frames, at most kMaxFramesPerFile
    std::int64_t stated_frames = 0;  ///< Number of Frames as the header states it
};

/// Reads the elements up to Columns (0028,0011) of the file at `path`: its first 64 KiB, and
/// up to 1 MiB where the elements before Columns are longer.
HeaderSize header_size(const std::filesystem::path& path);

/// Finds the file a Referenced File ID names under `root`: each component as given, else the
/// one entry of its folder whose name matches once normalized (ISO 9660 discs may change a
/// name's case and append a version ";1" or a dot). Listings are cached per folder. A file
/// that resolves (through links) outside `root` is not one of the disc's, and not read.
class FileFinder {
public:
    explicit FileFinder(std::filesystem::path root);

    struct Found {
        std::optional<std::filesystem::path> path;  ///< the file, when found inside the root
        bool outside = false;                       ///< found, but a link leads outside the root
    };
    Found find(const std::vector<std::string>& components);

private:
    const std::map<std::string, std::string>& listing(const std::filesystem::path& dir);
    std::filesystem::path root_, real_root_;
    std::map<std::string, std::map<std::string, std::string>> cache_;
};

}  // namespace vistf::io::dicomdir
