#pragma once
// Fixation lists as CSV with a header row naming the columns: `image,subject,x,y` required,
// `duration_ms` (or `duration`) and `eye` (L/R) optional, other columns (e.g. fix_index)
// ignored. Each (image, subject) pair becomes one trial whose stimulus is the image name.
// Positions are 1-based pixel positions by default, as in MATLAB and the OSIE/MIT data
// (pixel = round(x) - 1); `zero_based` reads them as 0-based. Errors name file and line.
#include <filesystem>
#include <string>
#include <string_view>

#include "engine/io/gaze_recording.hpp"

namespace vistf::io {

GazeRecording parse_fixation_csv(std::string_view text, const std::string& name, bool zero_based = false);
GazeRecording read_fixation_csv(const std::filesystem::path& path, bool zero_based = false);

}  // namespace vistf::io
