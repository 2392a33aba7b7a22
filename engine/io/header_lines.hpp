#pragma once
// Reads the text header shared by NRRD and MetaImage: lines up to a terminator, with the
// byte offset where the payload starts. Bounded so a binary file cannot stall us.
#include <string>
#include <string_view>
#include <vector>

#include "engine/io/bytes.hpp"

namespace vistf::io {

struct HeaderLines {
    std::vector<std::string> lines;
    std::size_t data_offset = 0;  ///< first byte after the header
    bool ended_by_blank = false;  ///< NRRD: a blank line separates header from data
};

/// Splits `file` into lines until a blank line (if `stop_at_blank`), until `stop` returns
/// true for a line (that line included), or until the end of the file.
template <class Stop>
HeaderLines read_header_lines(ByteView file, bool stop_at_blank, Stop stop, std::size_t max_bytes = 1 << 20) {
    HeaderLines h;
    const std::string_view text = as_text(file.subspan(0, std::min(file.size(), max_bytes)));
    std::size_t pos = 0;
    while (pos < text.size()) {
        std::size_t end = text.find('\n', pos);
        const bool last = end == std::string_view::npos;
        if (last) end = text.size();
        std::string_view line = text.substr(pos, end - pos);
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        pos = last ? end : end + 1;
        if (stop_at_blank && line.empty()) {
            h.ended_by_blank = true;
            break;
        }
        h.lines.emplace_back(line);
        if (stop(line)) break;
    }
    h.data_offset = pos;
    return h;
}

}  // namespace vistf::io
