// The attention pipeline (attention_analysis.hpp) on the OSIE recordings: the map it builds
// is the benchmark's reference map of image 1001, and ap and Q are those of the reference map
// under the same AOIs; bad parameters and unmatched stimuli are refused by name.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "compute/attention/attention_analysis.hpp"
#include "compute/attention/image_files.hpp"
#include "engine/util/errors.hpp"
#include "tests/support/paths.hpp"

using namespace vistf;
using namespace vistf::attention;

namespace {

using test::osie;

AttentionParams osie_params(const std::string& stimulus) {
    AttentionParams p;
    p.fixation_files = {osie("osie_fixations_1001-1011.csv").string()};
    p.selection.stimulus = stimulus;
    return p;
}

std::filesystem::path write_aois(const std::filesystem::path& dir) {
    const auto path = dir / "aoi.json";
    std::ofstream(path) << R"({"aois": [{"name": "centre", "importance": 0.7, "circle": [400, 300, 120]},
        {"name": "top-left", "importance": 0.3, "polygon": [[0, 0], [300, 0], [300, 200], [0, 200]]}]})";
    return path;
}

}  // namespace

TEST(AttentionAnalysis, OsieMapAndQualityAreThoseOfTheReferenceMap) {
    VISTF_REQUIRE_SHARED(osie("osie1001_fixmap_fc8.png"));
    AttentionParams p = osie_params("1001.jpg");
    p.aoi_file = write_aois(test::scratch_dir()).string();
    const AttentionResult r = analyse_attention(800, 600, p);
    EXPECT_EQ(r.fixations.total.used, 141u);
    EXPECT_EQ(r.fixations.participants.size(), 15u);
    const Map ref = read_grey_map(osie("osie1001_fixmap_fc8.png"));
    ASSERT_TRUE(r.map.same_size(ref));
    double worst = 0;
    for (std::size_t i = 0; i < ref.size(); ++i) worst = std::max(worst, std::abs(r.map.v[i] - ref.v[i]));
    EXPECT_LE(worst, 1e-3);
    ASSERT_TRUE(r.quality);
    ASSERT_EQ(r.aois.size(), 2u);
    const AttentionQuality expected = attention_quality(ref, r.aois);
    for (std::size_t i = 0; i < 2; ++i) EXPECT_NEAR(r.quality->aois[i].ap, expected.aois[i].ap, 0.05) << r.aois[i].name;
    EXPECT_NEAR(r.quality->quality, expected.quality, 5e-4);
    // Q is eq. 6.2 over the percentages.
    EXPECT_NEAR(r.quality->quality, (0.7 * r.quality->aois[0].ap + 0.3 * r.quality->aois[1].ap) / 100, 1e-12);
    EXPECT_GT(r.quality->aois[0].ap, 10.0);  // people look at the centre of this image
}

TEST(AttentionAnalysis, WithoutAoisThereIsAMapButNoQuality) {
    VISTF_REQUIRE_SHARED(osie("osie_fixations_1001-1011.csv"));
    const AttentionResult r = analyse_attention(800, 600, osie_params("1002.jpg"));
    EXPECT_FALSE(r.quality);
    EXPECT_GT(sum(r.map), 0.0);
    EXPECT_NE(fixation_summary(r.fixations, "1002.jpg").find("on 1002.jpg: "), std::string::npos);
}

TEST(AttentionAnalysis, RefusesBadParametersAndStimuliWithoutFixations) {
    VISTF_REQUIRE_SHARED(osie("osie_fixations_1001-1011.csv"));
    EXPECT_THROW(analyse_attention(800, 600, AttentionParams{}), UsageError);
    AttentionParams p = osie_params("1001.jpg");
    p.cutoff_cycles = 0;
    try {
        analyse_attention(800, 600, p);
        FAIL() << "a zero cut-off was accepted";
    } catch (const InvalidParameter& e) {
        EXPECT_EQ(e.name(), "cutoff");
    }
    try {
        analyse_attention(800, 600, osie_params("9999.jpg"));
        FAIL() << "a stimulus nobody saw was accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("9999.jpg"), std::string::npos) << e.what();
    }
    AttentionParams missing = osie_params("1001.jpg");
    missing.fixation_files = {(test::scratch_dir() / "none.csv").string()};
    EXPECT_THROW(analyse_attention(800, 600, missing), InputError);
}

TEST(AttentionImages, OverlaysAreTransparentAtAndBelowTheirMapsMedian) {
    RgbImage grey;
    grey.width = 40;
    grey.height = 30;
    grey.rgb.assign(3 * 40 * 30, 0.5f);
    // A saliency-like map: a base level of 0.3 everywhere, a peak of 1 in one corner.
    Map saliency(40, 30, 0.3);
    saliency.at(2, 2) = 1.0;
    saliency.at(3, 2) = 0.65;
    const RgbImage over = heat_overlay(grey, saliency);
    EXPECT_EQ(over.rgb[3 * (15 * 40 + 20)], 0.5f);  // the base level: the stimulus as it is
    EXPECT_GT(over.rgb[3 * (2 * 40 + 2)], over.rgb[3 * (2 * 40 + 2) + 2] + 0.2f);  // the peak: red over grey
    const float half = over.rgb[3 * (2 * 40 + 3) + 1];  // halfway up the ramp: visibly tinted
    EXPECT_GT(std::fabs(half - 0.5f), 0.05f);
    // A fixation-like map (mostly zero) blends by its value, as before.
    Map fixations(40, 30, 0.0);
    fixations.at(5, 5) = 0.5;
    const RgbImage f = heat_overlay(grey, fixations);
    EXPECT_EQ(f.rgb[0], 0.5f);
    EXPECT_NE(f.rgb[3 * (5 * 40 + 5) + 1], 0.5f);
    // The colour bar: beside the picture, as tall as it.
    const RgbImage bar = with_colour_bar(over, saliency, "saliency");
    EXPECT_GT(bar.width, over.width);
    EXPECT_EQ(bar.height, over.height);
    EXPECT_EQ(bar.rgb[3 * (15 * static_cast<std::size_t>(bar.width) + 20)], 0.5f);  // the picture unchanged
}

TEST(AttentionImages, ShrinkingAveragesTheAreaEachPixelCovers) {
    RgbImage im;
    im.width = 8;
    im.height = 4;
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 8; ++x)
            for (int k = 0; k < 3; ++k) im.rgb.push_back(x < 4 ? 0.0f : (x == 4 ? 0.5f : 1.0f));
    const RgbImage s = shrunk_to_width(im, 2);
    ASSERT_EQ(s.width, 2);
    ASSERT_EQ(s.height, 1);
    EXPECT_FLOAT_EQ(s.rgb[0], 0.0f);
    EXPECT_FLOAT_EQ(s.rgb[3], (0.5f + 1 + 1 + 1) / 4);
    EXPECT_EQ(shrunk_to_width(im, 8).rgb, im.rgb);  // not enlarged
    EXPECT_EQ(shrunk_to_width(im, 20).width, 8);
}
