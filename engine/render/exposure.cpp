#include "engine/render/exposure.hpp"

#include <algorithm>
#include <cmath>

namespace vistf {

namespace {

// Images larger than this are metered on every n-th pixel.
constexpr std::size_t kMeteredPixels = 1 << 18;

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

// The gain a pixel of accumulated opacity `a` gets: all of g on the foreground, fading to 1
// (as rendered) over the haze below it, so that the gain lifts the volume, not the faint
// veil of nearly transparent samples around it (the air of a CT, the noise of an MR).
float gain_for(float a, float g) {
    const float t = std::clamp((a - kHazeAlpha) / (kForegroundAlpha - kHazeAlpha), 0.0f, 1.0f);
    return 1.0f + (g - 1.0f) * t * t * (3.0f - 2.0f * t);
}

// `rgba` (premultiplied) times its gain, its luma rolled off and its hue and saturation kept:
// all three channels scale by one factor, no more than brings the largest to 1.
std::array<float, 3> displayed(const float* rgba, float g) {
    g = gain_for(rgba[3], g);
    const float y = luma(rgba), top = std::max({rgba[0], rgba[1], rgba[2]});
    if (y <= 0 || top <= 0) return {0, 0, 0};
    const float k = std::min(roll_off(g * y, g) / y, 1.0f / top);
    return {rgba[0] * k, rgba[1] * k, rgba[2] * k};
}

// The legibility measure: the mean of the lumas (0..255, over black) above kVisibleGrey.
struct VisibleMean {
    double sum = 0;
    std::size_t n = 0;
    void add(double y) {
        if (y > kVisibleGrey) {
            sum += y;
            ++n;
        }
    }
    double mean() const { return n ? sum / static_cast<double>(n) : 0.0; }
};

// The legibility measure of the pixels in `colours` displayed at gain g.
double displayed_luma(const std::vector<std::array<float, 4>>& colours, float g) {
    VisibleMean m;
    for (const auto& c : colours) m.add(255.0 * luma(displayed(c.data(), g).data()));
    return m.mean();
}

}  // namespace

// The rule (auto-exposure, as a camera meters a scene): the lowest gain in [1, kMaxAutoGain]
// at which the pixels a person sees (brighter than grey 8 over black) have a mean luma of
// kTargetLuma. Raising the gain brightens every pixel but also makes faint ones visible,
// which pulls the mean down, so the mean need not grow steadily: the gain is found on a
// grid of 16 log steps, then by bisection inside the first step that reaches the target.
// Haze keeps gain 1 (gain_for), so it stays invisible and out of the mean. Never darkens: an
// image already that bright keeps gain 1, so presets that saturate are shown as before. Large
// images are metered on an even subsample of their pixels (the viewer meters every still
// frame).
double automatic_gain(const std::vector<RgbaImage>& images) {
    std::size_t pixels = 0;
    for (const auto& img : images) pixels += img.rgba.size() / 4;
    const std::size_t stride = std::max<std::size_t>(1, pixels / kMeteredPixels);
    std::vector<std::array<float, 4>> colours;
    std::size_t index = 0;
    for (const auto& img : images)
        for (std::size_t p = 0; p < img.rgba.size(); p += 4, ++index)
            if (index % stride == 0 && img.rgba[p + 3] >= kHazeAlpha) colours.push_back({img.rgba[p], img.rgba[p + 1], img.rgba[p + 2], img.rgba[p + 3]});
    const auto reaches = [&](double log_gain) { return displayed_luma(colours, static_cast<float>(std::exp(log_gain))) >= kTargetLuma; };
    if (colours.empty() || reaches(0.0)) return 1.0;
    constexpr int kSteps = 16;
    const double top = std::log(kMaxAutoGain);
    for (int i = 1; i <= kSteps; ++i) {
        double lo = top * (i - 1) / kSteps, hi = top * i / kSteps;
        if (!reaches(hi)) continue;
        for (int b = 0; b < 14; ++b) {
            const double mid = 0.5 * (lo + hi);
            (reaches(mid) ? hi : lo) = mid;
        }
        return std::exp(hi);
    }
    return kMaxAutoGain;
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
    VisibleMean m;
    for (const auto& img : displayed)
        for (std::size_t p = 0; p < img.rgba.size(); p += 4) m.add(255.0 * std::clamp(luma(&img.rgba[p]), 0.0f, 1.0f));
    return m.mean();
}

}  // namespace vistf
