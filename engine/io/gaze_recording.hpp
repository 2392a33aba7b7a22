#pragma once
// Eye-tracking fixations as read from a file, before they are placed on a stimulus: one
// recording holds trials (EyeLink START/END blocks, or one (image, subject) pair of a CSV
// list) and the fixations in them. Coordinates are as stored in the file.
#include <cstddef>
#include <string>
#include <vector>

namespace vistf::io {

struct GazeTrial {
    std::string id;        ///< TRIALID message, CSV "image/subject", or the 1-based block number
    std::string subject;   ///< participant: the CSV subject, or the recording's file stem
    std::string stimulus;  ///< from --stimulus-msg (ASC) or the CSV image column; may be empty
    std::size_t line = 0;  ///< line where the trial starts (for messages)
};

struct GazeFixation {
    char eye = 'R';          ///< 'L' or 'R' (CSV lists: 'R')
    double x = 0, y = 0;     ///< screen (ASC, 0-based pixels) or image (CSV) coordinates
    double duration_ms = 0;  ///< 0 when the file has none
    int trial = 0;           ///< index into GazeRecording::trials
};

struct GazeRecording {
    std::string source;                  ///< file name, for messages and reports
    int screen_width = 0, screen_height = 0;  ///< 0 when the file does not say
    int coordinate_base = 0;             ///< 1 for 1-based pixel positions (MATLAB/OSIE CSV)
    bool eyes_recorded = true;           ///< false: a CSV list without an eye column (every eye 'R')
    std::vector<GazeTrial> trials;
    std::vector<GazeFixation> fixations;
    std::vector<std::string> warnings;   ///< lines skipped safely, one message each
};

}  // namespace vistf::io
