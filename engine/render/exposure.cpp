#include "engine/render/exposure.hpp"

#include <algorithm>
#include <cmath>

namespace vistf {

namespace {

float luma(const float* px) { return 0.299f * px[0] + 0.587f * px[1] + 0.114f * px[2]; }

// Luma linear up to a knee, then a soft roll-off towards 1 (no flat white where a hard clip
// would be): mid-tones keep their ratios, highlights keep some shading. The knee moves from 1
// at gain 1 (the picture exactly as rendered) down to 0.8 as the gain grows.
float roll_off(float y, float g) {
    const float knee = 1.0f - 0.2f * (1.0f - 1.0f / g), room = 1.0f - knee;
    if (y <= knee) return y;
    if (room <= 0) return 1.0f;
    return knee + room * (1.0f - std::exp(-(y - knee) / room));
}

// `rgb` times `g`, its luma rolled off and its hue and saturation kept: all three channels
// scale by one factor, no more than brings the largest to 1.
std::array<float, 3> displayed(const float* rgb, float g) {
    const float y = luma(rgb), top = std::max({rgb[0], rgb[1], rgb[2]});
    if (y <= 0 || top <= 0) return {0, 0, 0};
    const float k = std::min(roll_off(g * y, g) / y, 1.0f / top);
    return {rgb[0] * k, rgb[1] * k, rgb[2] * k};
}

// Mean displayed luma (0..255, over black) of the foreground pixels' colours at gain g.
double displayed_luma(const std::vector<std::array<float, 3>>& colours, float g) {
    double sum = 0;
    for (const auto& c : colours) sum += 255.0 * luma(displayed(c.data(), g).data());
    return colours.empty() ? 0.0 : sum / static_cast<double>(colours.size());
}

}  // namespace

// The rule (auto-exposure, as a camera meters a scene): the gain at which the mean displayed
// luma of the foreground (pixels whose accumulated opacity is at least kForegroundAlpha, over
// black) is kTargetLuma, found by bisection on log gain in [1, kMaxAutoGain]. The metered set
// does not change with the gain, so the mean grows with it. Never darkens: an image already
// that bright keeps gain 1, so presets that saturate are shown as before.
double automatic_gain(const std::vector<RgbaImage>& images) {
    std::vector<std::array<float, 3>> colours;
    for (const auto& img : images)
        for (std::size_t p = 0; p < img.rgba.size(); p += 4)
            if (img.rgba[p + 3] >= kForegroundAlpha) colours.push_back({img.rgba[p], img.rgba[p + 1], img.rgba[p + 2]});
    if (colours.empty() || displayed_luma(colours, 1.0f) >= kTargetLuma) return 1.0;
    if (displayed_luma(colours, static_cast<float>(kMaxAutoGain)) <= kTargetLuma) return kMaxAutoGain;
    double lo = 0, hi = std::log(kMaxAutoGain);
    for (int i = 0; i < 24; ++i) {
        const double mid = 0.5 * (lo + hi);
        (displayed_luma(colours, static_cast<float>(std::exp(mid))) < kTargetLuma ? lo : hi) = mid;
    }
    return std::exp(hi);
}

ExposureStats expose(std::vector<RgbaImage>& images, double gain, const std::array<float, 4>& background) {
    ExposureStats s;
    s.gain = gain > 0 ? gain : automatic_gain(images);
    const float g = static_cast<float>(s.gain);
    std::size_t pixels = 0, foreground = 0;
    for (auto& img : images) {
        for (std::size_t p = 0; p < img.rgba.size(); p += 4) {
            float* px = &img.rgba[p];
            const float a = px[3];
            if (a >= kForegroundAlpha) ++foreground;
            const auto rgb = displayed(px, g);
            for (int c = 0; c < 3; ++c) px[c] = rgb[c] + (1.0f - a) * background[c];
            px[3] = a + (1.0f - a) * background[3];
        }
        pixels += img.rgba.size() / 4;
    }
    s.foreground_fraction = pixels ? static_cast<double>(foreground) / static_cast<double>(pixels) : 0.0;
    s.foreground_luma = foreground_luma(images);
    return s;
}

double foreground_luma(const std::vector<RgbaImage>& displayed) {
    double sum = 0;
    std::size_t n = 0;
    for (const auto& img : displayed)
        for (std::size_t p = 0; p < img.rgba.size(); p += 4)
            if (const double y = 255.0 * std::clamp(luma(&img.rgba[p]), 0.0f, 1.0f); y > 8) {
                sum += y;
                ++n;
            }
    return n ? sum / static_cast<double>(n) : 0.0;
}

}  // namespace vistf
