// Fixation maps and saliency metrics against the MIT-benchmark reference values of
// ../shared/attention/osie (README there): the map of image 1001 from the CSV must match
// osie1001_fixmap_fc8.png, and each metric must reproduce the published numbers.
#include <gtest/gtest.h>

#include <cmath>

#include "compute/attention/fixation_map.hpp"
#include "compute/attention/image_files.hpp"
#include "compute/attention/saliency_metrics.hpp"
#include "engine/io/fixation_csv.hpp"
#include "engine/util/errors.hpp"
#include "tests/support/paths.hpp"

using namespace vistf;
using namespace vistf::attention;

namespace {

using test::osie;

SelectedFixations osie_fixations(const std::string& image) {
    const auto rec = io::read_fixation_csv(osie("osie_fixations_1001-1011.csv"));
    SelectionOptions opt;
    opt.stimulus = image;
    return select_fixations({rec}, 800, 600, opt);
}

/// The union of the binary maps of the other ten images (shuffled-AUC negatives).
Map other_images_map() {
    const auto rec = io::read_fixation_csv(osie("osie_fixations_1001-1011.csv"));
    Map other(800, 600);
    for (int id = 1002; id <= 1011; ++id) {
        SelectionOptions opt;
        opt.stimulus = std::to_string(id) + ".jpg";
        const auto m = binary_fixation_map(select_fixations({rec}, 800, 600, opt));
        for (std::size_t i = 0; i < m.size(); ++i) other.v[i] = std::max(other.v[i], m.v[i]);
    }
    return other;
}

}  // namespace

TEST(FixationMap, BlurIsTheFftDefinitionOnASmallImage) {
    // Direct evaluation of antonioGaussian's definition (DFT of the zero-padded image, times
    // G, inverse DFT, real part, crop) on a 5 x 3 image padded to 8 x 8.
    Map b(5, 3);
    b.at(1, 1) = 1;
    b.at(4, 0) = 2;
    b.at(0, 2) = 0.5;
    const double fc = 1.5, s = fc / std::sqrt(std::log(2.0));
    const int n = 8;
    const Map got = mit_gaussian_blur(b, fc);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x) {
            double re = 0;
            for (int fy = -n / 2; fy < n / 2; ++fy)
                for (int fx = -n / 2; fx < n / 2; ++fx) {
                    const double g = std::exp(-(fx * fx + fy * fy) / (s * s));
                    for (int y0 = 0; y0 < 3; ++y0)
                        for (int x0 = 0; x0 < 5; ++x0) {
                            const double phase = 2 * M_PI * (fx * (x - x0) + fy * (y - y0)) / n;
                            re += g * b.at(x0, y0) * std::cos(phase);
                        }
                }
            EXPECT_NEAR(got.at(x, y), re / (n * n), 1e-12) << x << "," << y;
        }
}

TEST(FixationMap, Osie1001MatchesTheBenchmarkReference) {
    VISTF_REQUIRE_SHARED(osie("osie1001_fixmap_fc8.png"));
    const auto sel = osie_fixations("1001.jpg");
    EXPECT_EQ(sel.total.used, 141u);
    EXPECT_EQ(sel.participants.size(), 15u);
    const Map ours = fixation_map(sel);
    const Map ref = read_grey_map(osie("osie1001_fixmap_fc8.png"));
    ASSERT_TRUE(ours.same_size(ref));
    double worst = 0;
    for (std::size_t i = 0; i < ref.size(); ++i) worst = std::max(worst, std::abs(ours.v[i] - ref.v[i]));
    EXPECT_LE(worst, 1e-3);
    EXPECT_NEAR(ours.at(399, 299), 0.46047, 2e-5);  // README probe at (400, 300), 1-based
    EXPECT_NEAR(mean(ours), 0.079061, 2e-6);
    EXPECT_EQ(sum(binary_fixation_map(sel)), 141.0);
}

TEST(SaliencyMetrics, ReproduceTheOsieReferenceValues) {
    VISTF_REQUIRE_SHARED(osie("osie1001_fixmap_fc8.png"));
    const Map fixated = binary_fixation_map(osie_fixations("1001.jpg"));
    const Map fc = read_grey_map(osie("osie1001_fixmap_fc8.png"));
    const Map itti = read_grey_map(osie("osie1001_gbvs_ittikochmap_resized16.png"));
    const Map sr = read_grey_map(osie("osie1001_cv_spectralresidual16.png"));
    constexpr double tol = 1e-5;
    EXPECT_NEAR(auc_judd(itti, fixated), 0.643022, tol);
    EXPECT_NEAR(nss(itti, fixated), 0.361208, tol);
    EXPECT_NEAR(cc(itti, fc), 0.186307, tol);
    EXPECT_NEAR(sim(itti, fc), 0.408121, tol);
    EXPECT_NEAR(kl_divergence(itti, fc), 1.187856, tol);
    EXPECT_NEAR(auc_judd(sr, fixated), 0.565990, tol);
    EXPECT_NEAR(nss(sr, fixated), 0.045111, tol);
    EXPECT_NEAR(cc(sr, fc), 0.041377, tol);
    EXPECT_NEAR(sim(sr, fc), 0.355293, tol);
    EXPECT_NEAR(kl_divergence(sr, fc), 1.479716, tol);
    EXPECT_NEAR(auc_judd(fc, fixated), 0.935652, tol);
    // The random metrics, seeded: within 0.01 of the benchmark's (other RNG streams).
    EXPECT_NEAR(auc_judd(itti, fixated, /*jitter=*/true, 7), 0.643022, 0.01);
    EXPECT_NEAR(auc_borji(itti, fixated, 100, 0.1, 7), 0.586970, 0.01);
    EXPECT_NEAR(auc_shuffled(itti, fixated, other_images_map(), 100, 0.1, 7), 0.449801, 0.01);
}

TEST(SaliencyMetrics, SeededMetricsAreDeterministic) {
    Map s(40, 30), b(40, 30), o(40, 30);
    for (std::size_t i = 0; i < s.size(); ++i) s.v[i] = std::sin(0.37 * static_cast<double>(i)) + 1;
    b.at(3, 4) = b.at(20, 10) = b.at(33, 25) = 1;
    o.at(5, 5) = o.at(30, 20) = 1;
    EXPECT_EQ(auc_borji(s, b, 20, 0.1, 5), auc_borji(s, b, 20, 0.1, 5));
    EXPECT_EQ(auc_shuffled(s, b, o, 20, 0.1, 5), auc_shuffled(s, b, o, 20, 0.1, 5));
    EXPECT_NE(auc_borji(s, b, 20, 0.1, 5), auc_borji(s, b, 20, 0.1, 6));
}

TEST(SaliencyMetrics, PerfectAndUninformativePredictions) {
    Map b(50, 40), s(50, 40);
    b.at(10, 10) = b.at(30, 20) = 1;
    s.at(10, 10) = 1;  // saliency exactly at the fixations
    s.at(30, 20) = 0.9;
    EXPECT_NEAR(auc_judd(s, b), 1.0, 1e-12);
    // Ties among fixated values are not merged (the benchmark's rank-based TP): with both at
    // 1, the first threshold already counts the other fixated pixel as a false positive.
    s.at(30, 20) = 1;
    EXPECT_NEAR(auc_judd(s, b), 1.0 - 0.5 / (50 * 40 - 2), 1e-12);
    const Map flat(50, 40, 0.5);
    EXPECT_NEAR(nss(flat, b), 0.0, 1e-12);
    EXPECT_NEAR(sim(b, b), 1.0, 1e-12);
    EXPECT_NEAR(cc(b, b), 1.0, 1e-12);
    EXPECT_NEAR(kl_divergence(b, b), 0.0, 1e-12);
    EXPECT_NEAR(information_gain(s, b, flat), std::log2(0.5) - std::log2(kMatlabEps), 1e-6);  // a constant baseline normalises to 0
    EXPECT_THROW(nss(s, Map(50, 40)), InputError);  // no fixated pixel
}
