#pragma once
// EyeLink ASC files as written by SR Research's edf2asc (plain or gzip'd). What is read:
//   - EFIX events (`EFIX <eye> <start> <end> <duration> <x> <y> <pupil> [<xres> <yres>]`)
//     of either eye, with the trial they fall in;
//   - trials from START ... END blocks, labelled by the last `TRIALID` message before them;
//   - the screen size from `DISPLAY_COORDS left top right bottom` (inclusive pixel bounds), or
//     from `GAZE_COORDS` when there is no DISPLAY_COORDS. Some recorders write exclusive
//     GAZE_COORDS (0 0 1024 768): an odd width or height is taken to be such a bound;
//   - each trial's stimulus from the first message since the previous END that matches the
//     user's pattern, e.g. "IMAGE %s" (the %s part is the stimulus name).
// Sample lines, calibration blocks and the other known events (SFIX, SSACC/ESACC, SBLINK/
// EBLINK, INPUT, BUTTON, ...) are skipped. Unknown event types, fixations without a position
// (tracking lost: ".") or outside any trial, and a trial without END are counted warnings.
// Malformed known lines (non-numeric fields, bad eye) and files that are not ASC throw an
// InputError with the file name and line number.
#include <filesystem>
#include <string>
#include <string_view>

#include "engine/io/bytes.hpp"
#include "engine/io/gaze_recording.hpp"

namespace vistf::io {

struct AscOptions {
    std::string stimulus_msg;  ///< "IMAGE %s"-style pattern; empty: no stimulus names
    std::string subject;       ///< participant name; empty: the file stem
};

GazeRecording parse_eyelink_asc(std::string_view text, const std::string& name, const AscOptions& options = {});
/// Reads a .asc or .asc.gz file (gzip is detected by content, not by name).
GazeRecording read_eyelink_asc(const std::filesystem::path& path, const AscOptions& options = {});
/// The same from the file's bytes, already read (`path` names it and gives the subject).
GazeRecording eyelink_from_bytes(Bytes bytes, const std::filesystem::path& path, const AscOptions& options = {});

/// Matches `message` against a pattern with one "%s": the literal text before it must
/// start the message, the text after it (if any) must follow the capture; the capture
/// (trimmed, non-empty) is the stimulus name. A pattern without %s must equal the message.
bool match_stimulus_pattern(std::string_view pattern, std::string_view message, std::string& captured);

}  // namespace vistf::io
