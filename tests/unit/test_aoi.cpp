// Areas of interest: shapes rasterise where they should, attention percentages add up,
// Q weights them, rankings order by Q, and malformed AOI files fail naming the AOI.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "compute/attention/aoi.hpp"
#include "compute/attention/image_files.hpp"
#include "engine/util/errors.hpp"
#include "tests/support/paths.hpp"

using namespace vistf;
using namespace vistf::attention;

TEST(Aoi, ShapesRasteriseAtPixelCentres) {
    const auto aois = parse_aois(R"({"aois": [{"name": "disc", "circle": [50, 40, 20]},
        {"name": "tri", "importance": 0.5, "polygon": [[0, 0], [10, 0], [0, 10]]}]})", "t.json", ".", read_grey_map);
    ASSERT_EQ(aois.size(), 2u);
    const Map disc = rasterize(aois[0], 100, 80), tri = rasterize(aois[1], 100, 80);
    EXPECT_NEAR(sum(disc), std::numbers::pi * 400, 30);
    EXPECT_EQ(disc.at(50, 40), 1.0);
    EXPECT_EQ(disc.at(50, 19), 0.0);  // centre (50.5, 19.5) is 20.5 away
    EXPECT_EQ(sum(tri), 45.0);        // centres (i + 0.5, j + 0.5) with i + j + 1 < 10
    EXPECT_EQ(aois[1].importance, 0.5);
    EXPECT_EQ(aois[0].importance, 1.0);
}

TEST(Aoi, MaskFilesAreRelativeToTheJson) {
    const auto dir = test::scratch_dir();
    Map mask(20, 10);
    for (int x = 0; x < 5; ++x) mask.at(x, 2) = 1;
    write_grey16_png(dir / "m.png", mask);
    const auto aois = parse_aois(R"({"aois": [{"name": "row", "mask": "m.png"}]})", "t.json", dir, read_grey_map);
    EXPECT_EQ(sum(rasterize(aois[0], 20, 10)), 5.0);
    EXPECT_THROW(rasterize(aois[0], 30, 10), InputError);  // wrong size
    const auto direct = read_aois(dir / "m.png");  // a mask image as the AOI file
    ASSERT_EQ(direct.size(), 1u);
    EXPECT_EQ(direct[0].name, "m");
    EXPECT_EQ(sum(rasterize(direct[0], 20, 10)), 5.0);
}

TEST(Aoi, AttentionPercentagesAndQuality) {
    Map f(10, 10);
    for (int y = 0; y < 10; ++y)
        for (int x = 0; x < 10; ++x) f.at(x, y) = x < 5 ? 3.0 : 1.0;  // 75% of the mass on the left half
    const auto aois = parse_aois(R"({"aois": [{"name": "left", "importance": 2, "polygon": [[0, 0], [5, 0], [5, 10], [0, 10]]},
        {"name": "right", "importance": 1, "polygon": [[5, 0], [10, 0], [10, 10], [5, 10]]}]})", "t.json", ".", read_grey_map);
    const auto q = attention_quality(f, aois);
    EXPECT_NEAR(q.aois[0].ap, 75.0, 1e-12);
    EXPECT_NEAR(q.aois[1].ap, 25.0, 1e-12);
    EXPECT_NEAR(q.ap_outside, 0.0, 1e-12);
    EXPECT_NEAR(q.quality, 2 * 0.75 + 0.25, 1e-12);
    EXPECT_THROW(attention_quality(Map(10, 10), aois), InputError);  // empty map
}

TEST(Aoi, RankingOrdersByQualityAndSharesTies) {
    std::vector<RankedVisualization> rows(3);
    rows[0].image = "a", rows[0].quality.quality = 0.2;
    rows[1].image = "b", rows[1].quality.quality = 0.5;
    rows[2].image = "c", rows[2].quality.quality = 0.2;
    rank_by_quality(rows);
    EXPECT_EQ(rows[0].image, "b");
    EXPECT_EQ(rows[0].rank, 1);
    EXPECT_EQ(rows[1].image, "a");
    EXPECT_EQ(rows[1].rank, 2);
    EXPECT_EQ(rows[2].rank, 2);
    EXPECT_NE(ranking_markdown(rows).find("| 1 | b |"), std::string::npos);
}

TEST(Aoi, MalformedFilesNameTheProblem) {
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"not json", "not valid JSON"},
        {R"({"aois": [{"circle": [1, 2, 55555E55555555]}]})", "not valid JSON"},  // found by fuzz_aoi
        {R"({"aois": []})", "at least one AOI"},
        {R"({"aois": [{"name": "x"}]})", "aois[0] (x) needs exactly one of"},
        {R"({"aois": [{"circle": [1, 2, 3], "polygon": [[0,0],[1,0],[0,1]]}]})", "needs exactly one of"},
        {R"({"aois": [{"circle": [1, 2, -3]}]})", "radius must be positive"},
        {R"({"aois": [{"circle": [1, "a", 3]}]})", "aois[0].circle[1] must be a number"},
        {R"({"aois": [{"polygon": [[0, 0], [1, 1]]}]})", "at least three"},
        {R"({"aois": [{"importance": -1, "circle": [1, 2, 3]}]})", "must not be negative"},
        {R"({"aois": [{"mask": 7}]})", "must be a file name"},
    };
    for (const auto& [json, fragment] : cases) {
        try {
            parse_aois(json, "aoi.json", ".", read_grey_map);
            ADD_FAILURE() << json << ": parsed";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("aoi.json"), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
        }
    }
    const auto far = parse_aois(R"({"aois": [{"name": "far", "circle": [500, 500, 3]}]})", "aoi.json", ".", read_grey_map);
    EXPECT_THROW(rasterize(far[0], 10, 10), InputError);  // covers no pixel
}
