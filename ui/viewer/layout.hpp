#pragma once
// Where things go in the viewer's window, without a window: the 3-D view and the slice strip,
// the panel's tabs in rows, the width of fields beside their labels, the scale of a picture
// in the panel, text wrapped to the panel and the end of a path that a field shows. Sizes are
// in window pixels; text widths are measured by the caller (ImGui::CalcTextSize), so tests
// can give any.
#include <algorithm>
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "ui/viewer/viewer_state.hpp"

namespace vistf::viewer {

/// The panel's width at the window's left edge.
inline constexpr int kPanelWidth = 380;

/// Where the 3-D view and the slices go in the window.
struct Layout {
    Rect view;
    std::array<Rect, 3> slices;  // axial, coronal, sagittal, left to right
    bool show_slices = false;
};

/// The layout for a window of `w` x `h`: the panel on the left, the 3-D view right of it, and
/// with `slices` a strip of three square-ish slice views under the view.
inline Layout layout_for(int w, int h, bool slices) {
    Layout l;
    const int x0 = kPanelWidth, width = std::max(w - x0, 0);
    const int strip = slices ? std::min(width / 3, h / 3) : 0;
    l.view = {x0, 0, width, std::max(h - strip, 0)};
    l.show_slices = slices && strip > 0;
    for (int i = 0; i < 3; ++i) l.slices[i] = {x0 + i * (width / 3), h - strip, width / 3, strip};
    return l;
}

/// The row of each item when items of `widths` are laid left to right, `gap` apart, and a row
/// is full at `available`: each item keeps its whole width (a tab its whole label), an item
/// wider than a row gets a row of its own. Rows are numbered from 0.
inline std::vector<int> flow_rows(const std::vector<float>& widths, float available, float gap) {
    std::vector<int> rows(widths.size(), 0);
    int row = 0;
    float x = 0;
    for (std::size_t i = 0; i < widths.size(); ++i) {
        if (x > 0 && x + gap + widths[i] > available) {
            ++row;
            x = 0;
        }
        x += (x > 0 ? gap : 0) + widths[i];
        rows[i] = row;
    }
    return rows;
}

/// The width of a field (slider, combo, text input) whose label sits on its right, so that
/// the widest label of the panel still fits in `available` after a `gap`; at least `min_width`.
inline float field_width(float available, float widest_label, float gap, float min_width) {
    return std::max(min_width, available - widest_label - gap);
}

/// Pixels per bin for a picture of `bins` columns that is `width_at_one` wide at one pixel per
/// bin (its margins and axis labels do not grow with the scale): the largest scale at which it
/// fits in `available`, at least 1. Shown at that size it is never shrunk, so its labels keep
/// their size.
inline int pixels_per_bin(int bins, int width_at_one, int available) {
    if (bins <= 0) return 1;
    return std::max(1, 1 + (available - width_at_one) / bins);
}

/// The lines of `text` wrapped to `available` as the panel shows it: broken only at spaces and
/// at '\n' (Dear ImGui's TextWrapped also breaks after a '.', splitting "1.00" over two lines),
/// with a number kept on the line of the word before it, its label ("k 1.00", "scale 1.00)",
/// "itself: 0.0000"), unless that word ends in ',' or ';' (a list breaks between its items).
/// Only a word wider than a line (a path) is broken: after a '/' where one fits, else after
/// the last character that fits, never inside a UTF-8 sequence; a line holds at least one
/// character. Runs of spaces become one. `width_of(std::string_view)` measures text in the
/// units of `available`.
template <class Measure>
std::vector<std::string> wrap_words(std::string_view text, float available, Measure width_of) {
    const auto is_number = [](std::string_view w) {
        std::size_t i = 0;
        while (i < w.size() && (w[i] == '(' || w[i] == '[' || w[i] == '-' || w[i] == '+' || w[i] == '.')) ++i;
        return i < w.size() && w[i] >= '0' && w[i] <= '9';
    };
    const auto next_char = [](std::string_view w, std::size_t i) {
        ++i;
        while (i < w.size() && (static_cast<unsigned char>(w[i]) & 0xC0) == 0x80) ++i;
        return i;
    };
    // The bytes of `word`'s longest beginning that fits in `room` and ends after a '/' (more
    // than the '/'); failing that, with `anywhere`, the longest that fits, at least a character.
    const auto fitting = [&](std::string_view word, float room, bool anywhere) {
        std::size_t fits = 0, after_slash = 0;
        for (std::size_t i = next_char(word, 0);; i = next_char(word, i)) {
            if (width_of(word.substr(0, i)) > room) break;
            fits = i;
            if (i > 1 && word[i - 1] == '/') after_slash = i;
            if (i >= word.size()) break;
        }
        if (after_slash > 0) return after_slash;
        return anywhere ? std::max(fits, next_char(word, 0)) : std::size_t{0};
    };
    std::vector<std::string> lines;
    if (text.empty()) return lines;
    for (std::size_t start = 0; start <= text.size();) {
        const std::size_t end = std::min(text.find('\n', start), text.size());
        const std::string_view paragraph = text.substr(start, end - start);
        start = end + 1;
        // Its words, in units that stay on one line: a number with its label.
        std::vector<std::vector<std::string_view>> units;
        for (std::size_t i = 0; i < paragraph.size();) {
            const std::size_t j = std::min(paragraph.find(' ', i), paragraph.size());
            const std::string_view word = paragraph.substr(i, j - i);
            i = j + 1;
            if (word.empty()) continue;
            const bool glued = !units.empty() && is_number(word) && units.back().back().back() != ',' && units.back().back().back() != ';';
            if (glued) units.back().push_back(word);
            else units.push_back({word});
        }
        std::string line;
        const auto place = [&](std::string_view piece) {
            if (!line.empty()) {
                std::string longer = line + ' ' + std::string(piece);
                if (width_of(longer) <= available) {
                    line = std::move(longer);
                    return;
                }
                // A word wider than a line begins on this one where it can break after a '/'.
                if (width_of(piece) > available) {
                    if (const std::size_t n = fitting(piece, available - width_of(line + ' '), false); n > 0) {
                        line += ' ' + std::string(piece.substr(0, n));
                        piece.remove_prefix(n);
                    }
                }
                lines.push_back(std::move(line));
                line.clear();
            }
            while (width_of(piece) > available && piece.size() > 1) {
                const std::size_t n = fitting(piece, available, true);
                if (n >= piece.size()) break;
                lines.emplace_back(piece.substr(0, n));
                piece.remove_prefix(n);
            }
            line = std::string(piece);
        };
        for (const auto& u : units) {
            std::string joined(u.front());
            for (std::size_t k = 1; k < u.size(); ++k) joined.append(" ").append(u[k]);
            if (u.size() > 1 && width_of(joined) > available) {
                for (const auto w : u) place(w);  // a label and number wider than a line part after all
            } else {
                place(joined);
            }
        }
        lines.push_back(std::move(line));  // an empty paragraph is an empty line
    }
    return lines;
}

/// `path` as a field `available` wide shows it: whole when it fits, else "..." and as much of
/// its end as fits (the end names the file), never cutting a UTF-8 sequence. `width_of` as for
/// wrap_words.
template <class Measure>
std::string path_tail(const std::string& path, float available, Measure width_of) {
    if (width_of(path) <= available) return path;
    std::size_t from = path.size();  // the tail shown starts here
    while (from > 0) {
        std::size_t before = from - 1;
        while (before > 0 && (static_cast<unsigned char>(path[before]) & 0xC0) == 0x80) --before;
        if (width_of("..." + path.substr(before)) > available) break;
        from = before;
    }
    return "..." + path.substr(from);
}

}  // namespace vistf::viewer
