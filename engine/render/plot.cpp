#include "engine/render/plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/render/text.hpp"

namespace vistf {

namespace {

void put(RgbaImage& img, int x, int y, const std::array<float, 3>& c) {
    if (x < 0 || y < 0 || x >= static_cast<int>(img.width) || y >= static_cast<int>(img.height)) return;
    float* p = &img.rgba[4 * (static_cast<std::size_t>(y) * img.width + static_cast<std::size_t>(x))];
    p[0] = c[0];
    p[1] = c[1];
    p[2] = c[2];
    p[3] = 1;
}

// Bresenham, two pixels thick.
void line(RgbaImage& img, int x0, int y0, int x1, int y1, const std::array<float, 3>& c) {
    const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0), sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
    int err = dx + dy;
    while (true) {
        put(img, x0, y0, c);
        put(img, x0, y0 + 1, c);
        if (x0 == x1 && y0 == y1) break;
        const int e2 = 2 * err;
        if (e2 >= dy) { err += dy; x0 += sx; }
        if (e2 <= dx) { err += dx; y0 += sy; }
    }
}

}  // namespace

std::vector<double> x_ticks(double first, double last) {
    std::vector<double> out;
    const bool whole = first == std::round(first) && last == std::round(last) && std::abs(last) < 1e15 && std::abs(first) < 1e15;
    if (whole && last > first) {
        const double step = std::max(1.0, std::ceil((last - first) / 4));
        for (double v = first; v <= last + 1e-9; v += step) out.push_back(v);
        return out;
    }
    for (int k = 0; k <= 4; ++k) out.push_back(first + (last - first) * k / 4);
    return out;
}

RgbaImage line_plot(const std::vector<PlotSeries>& series, std::uint32_t w, std::uint32_t h, double y_min, double y_max, const PlotLabels& labels) {
    RgbaImage img;
    img.width = w;
    img.height = h;
    img.rgba.assign(4 * std::size_t{w} * h, 1.0f);
    if (y_min == y_max) {
        y_min = 1e300;
        y_max = -1e300;
        for (const auto& s : series)
            for (double v : s.y) { y_min = std::min(y_min, v); y_max = std::max(y_max, v); }
        if (!(y_max > y_min)) { y_min -= 1; y_max += 1; }
    }
    std::size_t longest = 1;
    for (const auto& s : series) longest = std::max(longest, s.y.size());
    const double x_first = labels.x_first, x_last = labels.x_first == labels.x_last ? double(longest - 1) : labels.x_last;
    // Room for the tick values left and below, and the title and legend above, when there is text.
    const bool text = has_font();
    const float px = 11;
    const int left = text ? 58 : 12, right = 12, top = text ? 24 : 12, bottom = text ? 36 : 12;
    const int pw = std::max(1, static_cast<int>(w) - left - right), ph = std::max(1, static_cast<int>(h) - top - bottom);
    const std::array<float, 3> grid{0.88f, 0.88f, 0.88f}, axis{0.4f, 0.4f, 0.4f}, ink{0.15f, 0.15f, 0.15f};
    const std::vector<double> ticks = x_ticks(x_first, x_last);
    auto tick_x = [&](double v) { return left + (x_last > x_first ? static_cast<int>(std::lround(pw * (v - x_first) / (x_last - x_first))) : 0); };
    for (int k = 0; k <= 4; ++k) {
        const int y = top + ph * k / 4;
        line(img, left, y, left + pw, y, grid);
    }
    for (double v : ticks) line(img, tick_x(v), top, tick_x(v), top + ph, grid);
    line(img, left, top + ph, left + pw, top + ph, axis);
    line(img, left, top, left, top + ph, axis);
    for (const auto& s : series) {
        if (s.y.empty()) continue;
        auto px_of = [&](std::size_t i) { return left + (s.y.size() > 1 ? static_cast<int>(std::lround(pw * static_cast<double>(i) / (s.y.size() - 1))) : 0); };
        auto py = [&](double v) { return top + ph - static_cast<int>(std::lround(ph * std::clamp((v - y_min) / (y_max - y_min), 0.0, 1.0))); };
        for (std::size_t i = 1; i < s.y.size(); ++i) line(img, px_of(i - 1), py(s.y[i - 1]), px_of(i), py(s.y[i]), s.rgb);
        if (s.y.size() == 1) put(img, px_of(0), py(s.y[0]), s.rgb);
    }
    if (!text) return img;
    char buf[32];
    for (int k = 0; k <= 4; ++k) {
        std::snprintf(buf, sizeof buf, "%.3g", y_max - (y_max - y_min) * k / 4);
        draw_text(img, left - 4 - text_width(buf, px), top + ph * k / 4 - 7, buf, px, ink);
    }
    for (double v : ticks) {
        std::snprintf(buf, sizeof buf, "%.4g", v);
        const int tw = text_width(buf, px);
        draw_text(img, std::clamp(tick_x(v) - tw / 2, 0, static_cast<int>(w) - tw), top + ph + 3, buf, px, ink);
    }
    if (!labels.x.empty()) draw_text(img, left + (pw - text_width(labels.x, px)) / 2, top + ph + 18, labels.x, px, ink);
    if (!labels.y.empty()) draw_text(img, 2, 4, labels.y, px, ink);
    std::string title = labels.title;
    if (!title.empty()) draw_text(img, left + (pw - text_width(title, px + 1)) / 2, 4, title, px + 1, ink);
    // The legend, top right inside the plot: a swatch and the name of each named series.
    int ly = top + 4;
    for (const auto& s : series) {
        if (s.name.empty()) continue;
        const int tw = text_width(s.name, px), x0 = left + pw - tw - 22;
        for (int dy = 0; dy < 3; ++dy) line(img, x0, ly + 6 + dy / 2, x0 + 14, ly + 6 + dy / 2, s.rgb);
        draw_text(img, x0 + 18, ly, s.name, px, ink);
        ly += 14;
    }
    return img;
}

}  // namespace vistf
