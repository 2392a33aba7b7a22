#include "engine/render/plot.hpp"

#include <algorithm>
#include <cmath>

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

RgbaImage line_plot(const std::vector<PlotSeries>& series, std::uint32_t w, std::uint32_t h, double y_min, double y_max) {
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
    const int margin = 12, pw = static_cast<int>(w) - 2 * margin, ph = static_cast<int>(h) - 2 * margin;
    const std::array<float, 3> grid{0.88f, 0.88f, 0.88f}, axis{0.4f, 0.4f, 0.4f};
    for (int k = 0; k <= 4; ++k) {
        const int y = margin + ph * k / 4, x = margin + pw * k / 4;
        line(img, margin, y, margin + pw, y, grid);
        line(img, x, margin, x, margin + ph, grid);
    }
    line(img, margin, margin + ph, margin + pw, margin + ph, axis);
    line(img, margin, margin, margin, margin + ph, axis);
    for (const auto& s : series) {
        if (s.y.empty()) continue;
        auto px = [&](std::size_t i) { return margin + (s.y.size() > 1 ? static_cast<int>(std::lround(pw * static_cast<double>(i) / (s.y.size() - 1))) : 0); };
        auto py = [&](double v) { return margin + ph - static_cast<int>(std::lround(ph * std::clamp((v - y_min) / (y_max - y_min), 0.0, 1.0))); };
        for (std::size_t i = 1; i < s.y.size(); ++i) line(img, px(i - 1), py(s.y[i - 1]), px(i), py(s.y[i]), s.rgb);
        if (s.y.size() == 1) put(img, px(0), py(s.y[0]), s.rgb);
    }
    return img;
}

}  // namespace vistf
