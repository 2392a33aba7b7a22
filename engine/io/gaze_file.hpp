#pragma once
// A fixation file of either kind, told apart by content: a CSV list when its first line
// is a comma-separated header naming "image", else an EyeLink ASC file (plain or gzip'd).
// The file is read once.
#include <filesystem>

#include "engine/io/eyelink_asc.hpp"
#include "engine/io/fixation_csv.hpp"

namespace vistf::io {

GazeRecording read_gaze_file(const std::filesystem::path& path, const AscOptions& asc_options, bool csv_zero_based);

}  // namespace vistf::io
