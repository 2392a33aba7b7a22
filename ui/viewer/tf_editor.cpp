#include "ui/viewer/tf_editor.hpp"

#include <algorithm>
#include <cmath>

namespace vistf::viewer {

namespace {

// What the canvas outlines: half_size for a rectangle, two sigma for a Gaussian.
std::array<double, 2> extent(const TfWidget& w) {
    const double k = w.shape == TfWidget::Shape::gaussian ? 2.0 : 1.0;
    return {k * w.half_size[0], k * w.half_size[1]};
}

bool inside(const TfWidget& w, double x, double y) {
    const auto e = extent(w);
    const double dx = (x - w.centre[0]) / e[0], dy = (y - w.centre[1]) / e[1];
    return w.shape == TfWidget::Shape::rectangle ? std::fabs(dx) <= 1 && std::fabs(dy) <= 1 : dx * dx + dy * dy <= 1;
}

std::array<double, 2> handle(const TfWidget& w) {
    const auto e = extent(w);
    return {w.centre[0] + e[0], w.centre[1] + e[1]};
}

double clamp01(double v) { return std::clamp(v, 0.0, 1.0); }

std::array<float, 4> curve_at(const std::vector<ControlPoint>& c, double x) {
    if (c.empty()) return {0, 0, 0, 0};
    const TransferFunction t = from_control_points(c, 1024);
    return t.rgba[std::min<std::size_t>(1023, static_cast<std::size_t>(clamp01(x) * 1024))];
}

struct Canvas {
    Pixels& p;
    void put(int x, int y, std::array<std::uint8_t, 3> c) {
        if (x < 0 || y < 0 || x >= static_cast<int>(p.width) || y >= static_cast<int>(p.height)) return;
        std::uint8_t* d = &p.rgba[(static_cast<std::size_t>(y) * p.width + static_cast<std::size_t>(x)) * 4];
        d[0] = c[0];
        d[1] = c[1];
        d[2] = c[2];
    }
    int px(double x) const { return static_cast<int>(std::lround(x * (p.width - 1))); }
    int py(double y) const { return static_cast<int>(std::lround((1 - y) * (p.height - 1))); }
    void line(double x0, double y0, double x1, double y1, std::array<std::uint8_t, 3> c) {
        const int a = px(x0), b = py(y0), e = px(x1), f = py(y1);
        const int n = std::max({std::abs(e - a), std::abs(f - b), 1});
        for (int k = 0; k <= n; ++k) put(a + (e - a) * k / n, b + (f - b) * k / n, c);
    }
    void square(double x, double y, int r, std::array<std::uint8_t, 3> c) {
        for (int dy = -r; dy <= r; ++dy)
            for (int dx = -r; dx <= r; ++dx) put(px(x) + dx, py(y) + dy, c);
    }
};

std::array<std::uint8_t, 3> bright(const std::array<float, 4>& c) {
    const float m = std::max({c[0], c[1], c[2], 0.2f});
    return {static_cast<std::uint8_t>(255 * c[0] / m), static_cast<std::uint8_t>(255 * c[1] / m), static_cast<std::uint8_t>(255 * c[2] / m)};
}

}  // namespace

void begin_editing(TfEditor& e, const TransferFunction& tf) {
    e = TfEditor{};
    if (!tf.widgets.is_null()) {
        try {
            e.widgets = parse_widgets(tf.widgets, "TF");
            e.mode = TfEditor::Mode::widgets;
            e.gradient_bins = tf.is_2d() ? tf.gradient_bins : 64;
        } catch (const std::exception&) {
            e = TfEditor{};
        }
    } else if (tf.control_points.is_array() && !tf.is_2d()) {
        for (const auto& p : tf.control_points) {
            if (!p.contains("x") || !p.contains("rgba")) continue;
            e.curve.push_back({p["x"].get<double>(), p["rgba"].get<std::array<float, 4>>()});
        }
        std::stable_sort(e.curve.begin(), e.curve.end(), [](const ControlPoint& a, const ControlPoint& b) { return a.x < b.x; });
        if (e.curve.size() >= 2) e.mode = TfEditor::Mode::curve;
        else e.curve.clear();
    }
}

void start_widgets(TfEditor& e) {
    e = TfEditor{};
    e.mode = TfEditor::Mode::widgets;
}

void start_curve(TfEditor& e) {
    e = TfEditor{};
    e.mode = TfEditor::Mode::curve;
    e.curve = {{0.0, {0.0f, 0.0f, 0.0f, 0.0f}}, {0.5, {0.8f, 0.5f, 0.3f, 0.0f}}, {1.0, {1.0f, 1.0f, 0.9f, 0.8f}}};
}

void add_widget(TfEditor& e, TfWidget w) {
    if (e.mode != TfEditor::Mode::widgets) start_widgets(e);
    e.widgets.push_back(w);
    e.selected = static_cast<int>(e.widgets.size()) - 1;
}

void remove_selected(TfEditor& e) {
    if (e.selected < 0) return;
    if (e.mode == TfEditor::Mode::widgets && e.selected < static_cast<int>(e.widgets.size())) e.widgets.erase(e.widgets.begin() + e.selected);
    if (e.mode == TfEditor::Mode::curve && e.curve.size() > 2 && e.selected < static_cast<int>(e.curve.size())) e.curve.erase(e.curve.begin() + e.selected);
    e.selected = -1;
}

TransferFunction edited_tf(const TfEditor& e, const TransferFunction& current) {
    if (e.mode == TfEditor::Mode::none) return current;
    TransferFunction tf = e.mode == TfEditor::Mode::widgets ? from_widgets(e.widgets, 256, e.gradient_bins) : from_control_points(e.curve, 256);
    tf.intensity_domain = current.intensity_domain;
    tf.gradient_max = current.gradient_max;
    tf.provenance = {{"method", e.mode == TfEditor::Mode::widgets ? "viewer: 2-D widgets" : "viewer: 1-D curve"}};
    if (current.provenance.contains("input")) tf.provenance["input"] = current.provenance["input"];
    return tf;
}

int pick(const TfEditor& e, double x, double y, double radius) {
    if (e.mode == TfEditor::Mode::widgets) {
        for (int k = static_cast<int>(e.widgets.size()) - 1; k >= 0; --k)
            if (inside(e.widgets[static_cast<std::size_t>(k)], x, y)) return k;
        return -1;
    }
    int best = -1;
    double best_d = radius;
    for (std::size_t k = 0; k < e.curve.size(); ++k) {
        const double d = std::hypot(e.curve[k].x - x, e.curve[k].rgba[3] - y);
        if (d <= best_d) {
            best_d = d;
            best = static_cast<int>(k);
        }
    }
    return best;
}

void click(TfEditor& e, double x, double y) {
    e.selected = pick(e, x, y);
    if (e.mode != TfEditor::Mode::curve || e.selected >= 0 || x <= 0 || x >= 1) return;
    // A click beside the curve adds a point there, in the curve's colour at x.
    std::array<float, 4> c = curve_at(e.curve, x);
    c[3] = static_cast<float>(clamp01(y));
    const auto at = std::upper_bound(e.curve.begin(), e.curve.end(), x, [](double v, const ControlPoint& p) { return v < p.x; });
    e.selected = static_cast<int>(at - e.curve.begin());
    e.curve.insert(at, {x, c});
}

bool drag(TfEditor& e, double x0, double y0, double x1, double y1) {
    if (e.mode == TfEditor::Mode::widgets) {
        const bool on_handle = e.selected >= 0 && e.selected < static_cast<int>(e.widgets.size()) &&
                               std::hypot(handle(e.widgets[static_cast<std::size_t>(e.selected)])[0] - x0,
                                          handle(e.widgets[static_cast<std::size_t>(e.selected)])[1] - y0) <= 0.04;
        if (!on_handle) e.selected = pick(e, x0, y0);
        if (e.selected < 0) return false;
        TfWidget& w = e.widgets[static_cast<std::size_t>(e.selected)];
        if (on_handle) {
            const double k = w.shape == TfWidget::Shape::gaussian ? 2.0 : 1.0;
            w.half_size = {std::max(0.005, std::fabs(x1 - w.centre[0])) / k, std::max(0.005, std::fabs(y1 - w.centre[1])) / k};
        } else {
            w.centre = {clamp01(w.centre[0] + x1 - x0), clamp01(w.centre[1] + y1 - y0)};
        }
        return true;
    }
    if (e.mode != TfEditor::Mode::curve) return false;
    if (e.selected < 0 || e.selected >= static_cast<int>(e.curve.size())) e.selected = pick(e, x0, y0);
    if (e.selected < 0) return false;
    const std::size_t k = static_cast<std::size_t>(e.selected);
    ControlPoint& p = e.curve[k];
    // The ends stay at 0 and 1; inner points stay between their neighbours.
    if (k > 0 && k + 1 < e.curve.size()) p.x = std::clamp(p.x + x1 - x0, e.curve[k - 1].x, e.curve[k + 1].x);
    p.rgba[3] = static_cast<float>(clamp01(p.rgba[3] + y1 - y0));
    return true;
}

Pixels canvas_image(const TfEditor& e, const TransferFunction& tf, const CanvasHistogram& h, std::uint32_t width, std::uint32_t height) {
    Pixels out{width, height, std::vector<std::uint8_t>(std::size_t{width} * height * 4, 255)};
    if (width == 0 || height == 0) return out;
    const std::vector<float>& log_counts = h.log_counts;
    const std::uint32_t ni = std::max(h.ni, 1u), ng = std::max(h.ng, 1u);
    const bool have_counts = log_counts.size() == std::size_t{ni} * ng && !log_counts.empty();
    const bool curve = e.mode == TfEditor::Mode::curve;
    const float top = !have_counts ? 1.0f : std::max(*std::max_element(log_counts.begin(), log_counts.end()), 1e-6f);
    // 1-D views show the histogram's marginal over intensity as bars.
    std::vector<float> marginal(ni, 0.0f);
    if (curve && have_counts) {
        for (std::uint32_t g = 0; g < ng; ++g)
            for (std::uint32_t i = 0; i < ni; ++i) marginal[i] += std::expm1(log_counts[i + std::size_t{ni} * g]);
        for (float& m : marginal) m = std::log1p(m);
    }
    const float marginal_top = std::max(*std::max_element(marginal.begin(), marginal.end()), 1e-6f);
    for (std::uint32_t py = 0; py < height; ++py)
        for (std::uint32_t px = 0; px < width; ++px) {
            const double x = (px + 0.5) / width, y = 1 - (py + 0.5) / height;
            const double hx = h.scale * x + h.offset;
            float grey = 0.1f;
            if (have_counts && hx >= 0 && hx < 1) {
                const std::uint32_t i = std::min(ni - 1, static_cast<std::uint32_t>(hx * ni));
                if (curve) grey = marginal[i] / marginal_top >= y ? 0.35f : 0.1f;
                else grey = 0.1f + 0.6f * log_counts[i + std::size_t{ni} * std::min(ng - 1, static_cast<std::uint32_t>(y * ng))] / top;
            }
            std::array<float, 4> c{0, 0, 0, 0};
            if (!tf.rgba.empty()) {
                const std::uint32_t ti = std::min(tf.intensity_bins - 1, static_cast<std::uint32_t>(x * tf.intensity_bins));
                const std::uint32_t tg = curve || !tf.is_2d() ? 0 : std::min(tf.gradient_bins - 1, static_cast<std::uint32_t>(y * tf.gradient_bins));
                c = tf.at(ti, tg);
            }
            // Colour by the square root of opacity: faint opacities stay visible.
            const float a = curve ? (py + 10 >= height ? 1.0f : 0.0f) : std::sqrt(c[3]);
            std::uint8_t* d = &out.rgba[(std::size_t{py} * width + px) * 4];
            for (int k = 0; k < 3; ++k) d[k] = static_cast<std::uint8_t>(std::lround(255 * std::clamp(grey * (1 - a) + c[k] * a, 0.0f, 1.0f)));
        }
    Canvas cv{out};
    const std::array<std::uint8_t, 3> white{255, 255, 255};
    if (e.mode == TfEditor::Mode::widgets) {
        for (std::size_t k = 0; k < e.widgets.size(); ++k) {
            const TfWidget& w = e.widgets[k];
            const auto col = static_cast<int>(k) == e.selected ? white : bright(w.rgba);
            const auto ex = extent(w);
            if (w.shape == TfWidget::Shape::rectangle) {
                const double x0 = w.centre[0] - ex[0], x1 = w.centre[0] + ex[0], y0 = w.centre[1] - ex[1], y1 = w.centre[1] + ex[1];
                cv.line(x0, y0, x1, y0, col);
                cv.line(x1, y0, x1, y1, col);
                cv.line(x1, y1, x0, y1, col);
                cv.line(x0, y1, x0, y0, col);
            } else {
                for (int s = 0; s < 96; ++s) {
                    const double t0 = 2 * M_PI * s / 96, t1 = 2 * M_PI * (s + 1) / 96;
                    cv.line(w.centre[0] + ex[0] * std::cos(t0), w.centre[1] + ex[1] * std::sin(t0), w.centre[0] + ex[0] * std::cos(t1),
                            w.centre[1] + ex[1] * std::sin(t1), col);
                }
            }
            if (static_cast<int>(k) == e.selected) cv.square(handle(w)[0], handle(w)[1], 3, white);
        }
    } else if (curve) {
        for (std::size_t k = 0; k + 1 < e.curve.size(); ++k) cv.line(e.curve[k].x, e.curve[k].rgba[3], e.curve[k + 1].x, e.curve[k + 1].rgba[3], white);
        for (std::size_t k = 0; k < e.curve.size(); ++k)
            cv.square(e.curve[k].x, e.curve[k].rgba[3], static_cast<int>(k) == e.selected ? 4 : 2, static_cast<int>(k) == e.selected ? white : bright(e.curve[k].rgba));
    }
    return out;
}

}  // namespace vistf::viewer
