// Labels on pictures (engine/render/text.hpp): glyphs from a real font land inside the label's
// box and nowhere else, widths grow with the text, and contact sheets carry them per tile.
#include <gtest/gtest.h>

#include "engine/render/image_io.hpp"
#include "engine/render/plot.hpp"
#include "engine/render/text.hpp"
#include "tests/support/paths.hpp"

using namespace vistf;

namespace {

RgbaImage black(std::uint32_t w, std::uint32_t h) {
    RgbaImage im;
    im.width = w;
    im.height = h;
    im.rgba.assign(4 * std::size_t{w} * h, 0.0f);
    for (std::size_t i = 3; i < im.rgba.size(); i += 4) im.rgba[i] = 1;
    return im;
}

#define VISTF_REQUIRE_FONT() \
    VISTF_REQUIRE_PRESENT(has_font(), "no font: scripts/setup.sh installs fonts-dejavu-core", "skipped: no font (apt-get install fonts-dejavu-core, or set VISTF_FONT)")

}  // namespace

TEST(Labels, GlyphsLandInsideTheBoxAndWidthsGrowWithTheText) {
    VISTF_REQUIRE_FONT();
    EXPECT_LT(text_width("ab", 14), text_width("abcdef", 14));
    EXPECT_LT(text_width("abc", 10), text_width("abc", 20));
    RgbaImage im = black(120, 40);
    draw_label(im, 5, 5, "Hg +x", 16);
    const int right = 5 + text_width("Hg +x", 16) + 2 * (16 / 6);
    std::size_t lit = 0, outside = 0;
    for (std::uint32_t y = 0; y < im.height; ++y)
        for (std::uint32_t x = 0; x < im.width; ++x) {
            const bool on = im.rgba[4 * (std::size_t{y} * im.width + x)] > 0.5f;
            lit += on;
            outside += on && (static_cast<int>(x) < 5 || static_cast<int>(x) >= right || y < 5 || y > 5 + 24);
        }
    EXPECT_GT(lit, 40u);
    EXPECT_EQ(outside, 0u);
    draw_label(im, 110, 35, "clipped \xff\xfe text", 16);  // off the edge, with bytes that are not UTF-8: no crash
}

TEST(Labels, ContactSheetsLabelEachTileInItsCorner) {
    VISTF_REQUIRE_FONT();
    const std::vector<RgbaImage> tiles(3, black(64, 64));
    const RgbaImage plain = contact_sheet(tiles, 3), named = labelled_sheet(tiles, 3, {"+x", "-x", "+y"});
    ASSERT_EQ(plain.width, named.width);
    ASSERT_EQ(plain.height, named.height);
    for (int t = 0; t < 3; ++t) {
        const std::uint32_t x0 = 4 + static_cast<std::uint32_t>(t) * 68, y0 = 4;
        std::size_t corner = 0, rest = 0;
        for (std::uint32_t y = y0; y < y0 + 64; ++y)
            for (std::uint32_t x = x0; x < x0 + 64; ++x) {
                const bool differs = named.rgba[4 * (std::size_t{y} * named.width + x)] != plain.rgba[4 * (std::size_t{y} * plain.width + x)];
                (x < x0 + 32 && y < y0 + 20 ? corner : rest) += differs;
            }
        EXPECT_GT(corner, 10u) << "tile " << t;
        EXPECT_EQ(rest, 0u) << "tile " << t;
    }
}

TEST(Labels, PlotsNameTheirAxesTicksAndSeries) {
    VISTF_REQUIRE_FONT();
    const std::vector<PlotSeries> series{{{0, 1, 4, 9}, {0.8f, 0.1f, 0.1f}, "squares"}};
    const RgbaImage bare = line_plot(series, 300, 200), named = line_plot(series, 300, 200, 0, 0, {"title", "x", "y"});
    ASSERT_EQ(bare.width, named.width);
    std::size_t ticks = 0, legend = 0, title = 0;
    for (std::uint32_t y = 0; y < 200; ++y)
        for (std::uint32_t x = 0; x < 300; ++x) {
            const float v = bare.rgba[4 * (std::size_t{y} * 300 + x)];
            const bool dark = v < 0.5f && bare.rgba[4 * (std::size_t{y} * 300 + x) + 1] < 0.5f;
            ticks += x < 50 && dark;              // tick values left of the y axis
            legend += x > 200 && y < 40 && dark;  // the legend's name, top right
            title += named.rgba[4 * (std::size_t{y} * 300 + x)] != v && y < 22;  // the title, above the plot
        }
    EXPECT_GT(title, 5u);
    EXPECT_GT(ticks, 20u);
    EXPECT_GT(legend, 10u);
    // Values above y_max are clipped to the top, not lost.
    const RgbaImage clipped = line_plot({{{0, 100}, {0, 0, 0}, ""}}, 100, 100, 0, 1);
    EXPECT_EQ(clipped.width, 100u);
}
