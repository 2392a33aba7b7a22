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

std::filesystem::path osie(const std::string& f) { return test::shared_attention("osie/" + f); }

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
