#pragma once
// The TF tab's editor, without a window: 2-D widgets (rectangles, Gaussians) over the log
// IGM histogram, or a 1-D opacity curve of control points; what a mouse drag on the canvas
// does to them; and the canvas picture the app shows. Canvas coordinates are normalised:
// x = intensity over the TF's domain, y = gradient magnitude (widgets) or opacity (curve),
// both 0..1 with y upwards.
#include <cstdint>
#include <vector>

#include "engine/tf/tf_widgets.hpp"
#include "engine/tf/transfer_function.hpp"
#include "ui/viewer/pixels.hpp"

namespace vistf::viewer {

struct TfEditor {
    enum class Mode { none, widgets, curve };
    Mode mode = Mode::none;
    std::vector<TfWidget> widgets;
    std::vector<ControlPoint> curve;  ///< sorted by x
    int selected = -1;                ///< widget or curve point
    std::uint32_t gradient_bins = 64; ///< of the TF the widgets are drawn into
};

/// Edits what `tf` was made of: its widgets, else its control points; else (a TF of bins
/// only, such as auto-tf's) nothing until the panel starts a new one.
void begin_editing(TfEditor& e, const TransferFunction& tf);
/// Starts an empty 2-D editor, or a 1-D curve that ramps over the upper half of intensity.
void start_widgets(TfEditor& e);
void start_curve(TfEditor& e);
/// Adds a widget and selects it.
void add_widget(TfEditor& e, TfWidget w);
/// Removes the selected widget or curve point (a curve keeps at least two).
void remove_selected(TfEditor& e);

/// The TF being edited, with `current`'s domains (intensity, gradient maximum) kept.
TransferFunction edited_tf(const TfEditor& e, const TransferFunction& current);

/// The widget whose outline contains canvas point (x, y), topmost (last) first, or the curve
/// point within `radius`; -1 for none.
int pick(const TfEditor& e, double x, double y, double radius = 0.04);
/// Clicks select what is under them (pick); nothing under them deselects.
void click(TfEditor& e, double x, double y);
/// A drag from (x0, y0) to (x1, y1): from a widget's upper-right corner it resizes the
/// widget, from elsewhere on it it moves it; on the curve it moves the point. Returns whether
/// anything changed. Positions stay in [0, 1].
bool drag(TfEditor& e, double x0, double y0, double x1, double y1);

/// The log IGM histogram under the canvas: ni x ng counts, intensity fastest, gradient
/// upwards, over the volume's range; `scale` and `offset` map canvas x (the TF's intensity
/// domain) to the histogram's: h = scale * x + offset.
struct CanvasHistogram {
    std::vector<float> log_counts;
    std::uint32_t ni = 0, ng = 0;
    double scale = 1, offset = 0;
};

/// The canvas at `width` x `height`: the histogram in grey (the marginal over intensity as
/// bars for a curve), the TF's colours over it by opacity, and the widget outlines (the
/// selected one in white, with its resize handle) or the opacity curve with its points.
Pixels canvas_image(const TfEditor& e, const TransferFunction& tf, const CanvasHistogram& h, std::uint32_t width, std::uint32_t height);

}  // namespace vistf::viewer
