#include "engine/io/gaze_file.hpp"

#include "engine/util/text.hpp"

namespace vistf::io {

GazeRecording read_gaze_file(const std::filesystem::path& path, const AscOptions& asc_options, bool csv_zero_based) {
    Bytes bytes = read_file(path);
    if (!is_gzip(bytes)) {
        const std::string_view t = as_text(bytes);
        const std::string first = text::lower(text::trim(t.substr(0, t.find('\n'))));
        // A .csv name, or a comma-separated header naming the image column: a fixation list
        // (its parser then says which columns it expects).
        const bool csv_name = text::lower(path.extension().string()) == ".csv";
        if (csv_name || (first.find(',') != std::string::npos && first.find("image") != std::string::npos))
            return parse_fixation_csv(t, path.string(), csv_zero_based);
    }
    return eyelink_from_bytes(std::move(bytes), path, asc_options);
}

}  // namespace vistf::io
