#pragma once
// Where things go in the viewer's window, without a window: the 3-D view and the slice strip,
// the panel's tabs in rows, the width of fields beside their labels, and the scale of a
// picture in the panel. Sizes are in window pixels; text widths are measured by the caller
// (ImGui::CalcTextSize), so tests can give any.
#include <algorithm>
#include <array>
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

}  // namespace vistf::viewer
