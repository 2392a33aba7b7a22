// The Itti-Koch-Niebur saliency model: the normalisation operator on constructed maps, a
// pop-out stimulus, and OSIE image 1001 against the GBVS package's ittikochmap reference.
#include <gtest/gtest.h>

#include "compute/attention/fixation_map.hpp"
#include "compute/attention/image_files.hpp"
#include "compute/attention/itti_koch.hpp"
#include "compute/attention/saliency_metrics.hpp"
#include "engine/io/fixation_csv.hpp"
#include "tests/support/paths.hpp"

using namespace vistf;
using namespace vistf::attention;

TEST(IttiKoch, NormalisationPromotesOnePeakAndSuppressesMany) {
    Map one(40, 40), many(40, 40);
    one.at(20, 20) = 1.0;
    for (int y = 5; y < 40; y += 10)
        for (int x = 5; x < 40; x += 10) many.at(x, y) = 1.0;
    const Map n1 = itti_normalize(one), nm = itti_normalize(many);
    EXPECT_DOUBLE_EQ(n1.at(20, 20), 1.0);  // no other maxima: gain (1 - 0)^2
    EXPECT_DOUBLE_EQ(nm.at(5, 5), 0.0);    // all maxima equal: gain (1 - 1)^2
    Map two(40, 40);
    two.at(10, 10) = 1.0;
    two.at(30, 30) = 0.5;
    EXPECT_DOUBLE_EQ(itti_normalize(two).at(10, 10), 0.25);  // (1 - 0.5)^2
}

TEST(IttiKoch, ASingleColourTargetPopsOut) {
    RgbImage img;
    img.width = 256;
    img.height = 192;
    img.rgb.assign(3 * 256 * 192, 0.5f);
    for (int y = 120; y < 136; ++y)
        for (int x = 60; x < 76; ++x) {
            float* p = &img.rgb[3 * (static_cast<std::size_t>(y) * 256 + static_cast<std::size_t>(x))];
            p[0] = 0.9f, p[1] = 0.1f, p[2] = 0.1f;
        }
    const Map s = itti_koch(img).saliency;
    int bx = 0, by = 0;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x)
            if (s.at(x, y) > s.at(bx, by)) bx = x, by = y;
    EXPECT_NEAR(bx, 68, 12);
    EXPECT_NEAR(by, 128, 12);
    EXPECT_DOUBLE_EQ(s.at(bx, by), 1.0);
    EXPECT_LT(s.at(200, 40), 0.05);  // flat background far away
}

TEST(IttiKoch, Osie1001AgreesWithGbvsAndPredictsFixationsAsWell) {
    const auto dir = test::shared_attention("osie");
    VISTF_REQUIRE_SHARED(dir / "osie1001_gbvs_ittikochmap_resized16.png");
    const Map ours = itti_koch(read_rgb_image(dir / "1001.jpg")).saliency;
    const Map gbvs = read_grey_map(dir / "osie1001_gbvs_ittikochmap_resized16.png");
    ASSERT_TRUE(ours.same_size(gbvs));
    EXPECT_GE(cc(ours, gbvs), 0.7);
    SelectionOptions opt;
    opt.stimulus = "1001.jpg";
    const Map fixated = binary_fixation_map(select_fixations({io::read_fixation_csv(dir / "osie_fixations_1001-1011.csv")}, 800, 600, opt));
    EXPECT_GE(auc_judd(ours, fixated), auc_judd(gbvs, fixated));
    EXPECT_GE(nss(ours, fixated), nss(gbvs, fixated));
    EXPECT_EQ(itti_koch(read_rgb_image(dir / "1001.jpg")).saliency.v, ours.v);  // deterministic
}
