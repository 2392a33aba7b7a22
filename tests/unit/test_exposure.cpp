// The display exposure (engine/render/exposure.hpp): gain 1 is the ray caster's own
// compositing, the automatic gain meters the foreground to its target, never darkens, keeps
// hue and stops at its cap;
// highlights roll off softly instead of clipping.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/render/exposure.hpp"

using namespace vistf;

namespace {

// w x 1 pixels of premultiplied colour `rgb` times alpha `a` (as rendered over transparency),
// plus `empty` fully transparent pixels.
RgbaImage uniform(std::uint32_t w, std::array<float, 3> rgb, float a, std::uint32_t empty = 0) {
    RgbaImage img;
    img.width = w + empty;
    img.height = 1;
    for (std::uint32_t i = 0; i < w; ++i) img.rgba.insert(img.rgba.end(), {rgb[0] * a, rgb[1] * a, rgb[2] * a, a});
    img.rgba.resize(4 * std::size_t{img.width}, 0.0f);
    return img;
}

float luma(const float* p) { return 0.299f * p[0] + 0.587f * p[1] + 0.114f * p[2]; }

}  // namespace

TEST(Exposure, GainOneIsPlainCompositing) {
    // Bright pixels too: gain 1 rolls nothing off.
    std::vector<RgbaImage> img{uniform(10, {0.95f, 0.9f, 1.0f}, 0.98f, 5)};
    const RgbaImage before = img[0];
    const std::array<float, 4> bg{0.2f, 0.3f, 0.4f, 1.0f};
    const ExposureStats s = expose(img, 1.0, bg);
    EXPECT_EQ(s.gain, 1.0);
    for (std::size_t p = 0; p < before.rgba.size(); p += 4) {
        const float a = before.rgba[p + 3];
        for (int c = 0; c < 3; ++c) EXPECT_FLOAT_EQ(img[0].rgba[p + c], before.rgba[p + c] + (1 - a) * bg[c]) << p;
        EXPECT_FLOAT_EQ(img[0].rgba[p + 3], a + (1 - a) * bg[3]);
    }
    EXPECT_NEAR(s.foreground_fraction, 10.0 / 15.0, 1e-12);
}

TEST(Exposure, AutomaticGainMetersTheForegroundToTheTarget) {
    // A dim, uniform foreground: luma 0.05 as shown over black.
    std::vector<RgbaImage> img{uniform(100, {0.5f, 0.5f, 0.5f}, 0.1f, 100)};
    const double g = automatic_gain(img);
    EXPECT_GT(g, 1.0);
    EXPECT_LT(g, kMaxAutoGain);
    const ExposureStats s = expose(img, 0, {0, 0, 0, 1});
    EXPECT_DOUBLE_EQ(s.gain, g);
    EXPECT_NEAR(s.foreground_luma, kTargetLuma, 0.5);
    // Below the shoulder the gain is linear: 0.05 * g = 115 / 255.
    EXPECT_NEAR(g, kTargetLuma / 255.0 / 0.05, 1e-3);
}

TEST(Exposure, NeverDarkensAndStopsAtTheCap) {
    std::vector<RgbaImage> bright{uniform(50, {0.9f, 0.9f, 0.9f}, 0.9f)};
    EXPECT_EQ(automatic_gain(bright), 1.0);
    std::vector<RgbaImage> faint{uniform(50, {0.01f, 0.01f, 0.01f}, 0.02f)};
    EXPECT_EQ(automatic_gain(faint), kMaxAutoGain);
    std::vector<RgbaImage> empty{uniform(0, {0, 0, 0}, 0, 20)};
    EXPECT_EQ(automatic_gain(empty), 1.0);
}

TEST(Exposure, KeepsHueAndNeverExceedsWhite) {
    std::vector<RgbaImage> img{uniform(4, {0.8f, 0.4f, 0.1f}, 0.5f)};
    expose(img, 12.0, {0, 0, 0, 1});
    const float* px = img[0].rgba.data();
    EXPECT_LE(std::max({px[0], px[1], px[2]}), 1.0f);
    EXPECT_NEAR(px[1] / px[0], 0.5f, 1e-5);
    EXPECT_NEAR(px[2] / px[0], 0.125f, 1e-5);
    EXPECT_GT(luma(px), 0.5f * 0.4f);  // brighter than as rendered
}

TEST(Exposure, OneGainForEveryImageTakenTogether) {
    std::vector<RgbaImage> views{uniform(10, {0.5f, 0.5f, 0.5f}, 0.1f), uniform(10, {0.5f, 0.5f, 0.5f}, 0.3f)};
    const double g = automatic_gain(views);
    const ExposureStats s = expose(views, 0, {0, 0, 0, 1});
    EXPECT_DOUBLE_EQ(s.gain, g);
    EXPECT_NEAR(views[1].rgba[0] / views[0].rgba[0], 3.0f, 1e-4);  // relative brightness kept
}

TEST(Exposure, TheGainLiftsTheForegroundNotTheHaze) {
    // Haze (opacity 1/512, as rendered) beside a dim foreground (opacity 0.1).
    std::vector<RgbaImage> img{uniform(10, {0.5f, 0.5f, 0.5f}, 1.0f / 512), uniform(10, {0.5f, 0.5f, 0.5f}, 0.1f)};
    const std::vector<RgbaImage> before = img;
    const ExposureStats s = expose(img, 8.0, {0, 0, 0, 1});
    EXPECT_FLOAT_EQ(img[0].rgba[0], before[0].rgba[0]);              // haze: gain 1
    EXPECT_NEAR(img[1].rgba[0], 8.0f * before[1].rgba[0], 1e-5f);    // foreground: all of it
    // In between, more than 1 and less than the whole gain.
    std::vector<RgbaImage> mid{uniform(1, {0.5f, 0.5f, 0.5f}, 0.5f * (kHazeAlpha + kForegroundAlpha))};
    const float m0 = mid[0].rgba[0];
    expose(mid, 8.0, {0, 0, 0, 1});
    EXPECT_GT(mid[0].rgba[0], m0);
    EXPECT_LT(mid[0].rgba[0], 8.0f * m0);
    // The measure counts the lifted foreground, not the haze, which stays below grey 8.
    EXPECT_NEAR(s.foreground_luma, 255.0 * 8.0 * 0.05, 0.5);
}
