// The colour TF's pieces: the normalised DLT, Lab <-> sRGB against published values, and
// distinct segment colours on a histogram with separated clusters.
#include <cmath>

#include <gtest/gtest.h>

#include "compute/autotf/color_tf.hpp"

using namespace vistf;

TEST(ColorTf, DltMapsTheBoxCornersOntoTheTargetCorners) {
    const std::array<std::array<double, 2>, 4> src{{{12.5, 3.25}, {201.0, 3.25}, {201.0, 97.0}, {12.5, 97.0}}};
    const std::array<std::array<double, 2>, 4> dst{{{-100, -100}, {100, -100}, {100, 100}, {-100, 100}}};
    const Mat3 h = homography_dlt(src, dst);
    for (int i = 0; i < 4; ++i) {
        const auto p = apply_homography(h, src[i]);
        EXPECT_NEAR(p[0], dst[i][0], 1e-9);
        EXPECT_NEAR(p[1], dst[i][1], 1e-9);
    }
    // A general quadrilateral too (a true projective map).
    const std::array<std::array<double, 2>, 4> quad{{{0, 0}, {3, 0.5}, {2.5, 4}, {-0.5, 2}}};
    const Mat3 g = homography_dlt(quad, dst);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(apply_homography(g, quad[i])[0], dst[i][0], 1e-9);
}

TEST(ColorTf, LabConversionsMatchPublishedValues) {
    // sRGB primaries and white in CIELAB (D65), as tabulated by Lindbloom / colour-science.
    const struct { std::array<double, 3> rgb, lab; } ref[] = {
        {{1, 1, 1}, {100.0, 0.0, 0.0}},
        {{1, 0, 0}, {53.2408, 80.0925, 67.2032}},
        {{0, 1, 0}, {87.7347, -86.1827, 83.1793}},
        {{0, 0, 1}, {32.2970, 79.1875, -107.8602}},
        {{0.5, 0.5, 0.5}, {53.3890, 0.0, 0.0}},
    };
    for (const auto& r : ref) {
        const auto lab = srgb_to_lab(r.rgb);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(lab[k], r.lab[k], 2e-3) << k;
        bool in = false;
        const auto rgb = lab_to_srgb(r.lab, &in);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(rgb[k], r.rgb[k], 1e-4) << k;
    }
    bool in = true;
    lab_to_srgb({60, 100, 100}, &in);
    EXPECT_FALSE(in);
    const auto moved = lab_to_srgb_in_gamut({60, 100, 100});
    const auto back = srgb_to_lab(moved);
    EXPECT_NEAR(back[0], 60, 0.5);
    EXPECT_NEAR(std::atan2(back[2], back[1]), std::atan2(100.0, 100.0), 0.05) << "hue kept";
}

TEST(ColorTf, SeparatedClustersGetDistinctColours) {
    // Four Gaussian blobs in a 64 x 64 histogram.
    std::vector<double> counts(64 * 64, 0.0);
    const double cx[] = {10, 50, 15, 45}, cy[] = {10, 12, 50, 48};
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x)
            for (int k = 0; k < 4; ++k) {
                const double d2 = (x - cx[k]) * (x - cx[k]) + (y - cy[k]) * (y - cy[k]);
                if (d2 < 36) counts[static_cast<std::size_t>(y * 64 + x)] += 1000 * std::exp(-d2 / 8);
            }
    ColorTfParams p;
    p.segments = 4;
    const ColorTf c = color_transfer_function(counts, 64, 64, {64, 4}, p);
    ASSERT_EQ(c.rgb.size(), 4u);
    for (std::size_t a = 0; a < 4; ++a)
        for (std::size_t b = a + 1; b < 4; ++b) {
            double d = 0;
            for (int k = 0; k < 3; ++k) d += std::fabs(c.rgb[a][k] - c.rgb[b][k]);
            EXPECT_GT(d, 0.1) << "segments " << a << " and " << b << " look alike";
        }
    EXPECT_EQ(c.segmentation.labels[0], -1) << "empty bins are left out";
}
