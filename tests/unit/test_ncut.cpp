// Normalized cut on maps with a known answer, against k-means, and its edge cases.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "compute/ncut/ncut.hpp"
#include "engine/util/errors.hpp"
#include "tests/support/rand_index.hpp"

using namespace vistf;

namespace {

// k flat regions (vertical bands of different height, so not a trivial grid) with
// Gaussian noise; values 0, 1, 2, ... per region.
NcutInput flat_regions(int k, double noise, std::vector<int>& truth, std::uint32_t seed = 7) {
    NcutInput in{60, 48, {}, {}};
    std::mt19937 rng(seed);
    std::normal_distribution<double> n(0.0, noise);
    truth.clear();
    for (int y = 0; y < in.height; ++y)
        for (int x = 0; x < in.width; ++x) {
            const int region = std::min(k - 1, (x + (y / 12) * 3) * k / (in.width + 9));
            truth.push_back(region);
            in.values.push_back(static_cast<float>(region + n(rng)));
        }
    return in;
}

// 1-D k-means on the values (Lloyd, quantile initialisation): the baseline without space.
std::vector<int> kmeans_labels(const std::vector<float>& v, int k) {
    std::vector<float> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    std::vector<double> c(static_cast<std::size_t>(k));
    for (int j = 0; j < k; ++j) c[static_cast<std::size_t>(j)] = sorted[(2 * j + 1) * sorted.size() / (2 * k)];
    std::vector<int> l(v.size(), 0);
    for (int it = 0; it < 50; ++it) {
        std::vector<double> sum(static_cast<std::size_t>(k), 0), cnt(static_cast<std::size_t>(k), 0);
        for (std::size_t i = 0; i < v.size(); ++i) {
            int best = 0;
            for (int j = 1; j < k; ++j)
                if (std::fabs(v[i] - c[static_cast<std::size_t>(j)]) < std::fabs(v[i] - c[static_cast<std::size_t>(best)])) best = j;
            l[i] = best;
            sum[static_cast<std::size_t>(best)] += v[i];
            cnt[static_cast<std::size_t>(best)] += 1;
        }
        for (int j = 0; j < k; ++j)
            if (cnt[static_cast<std::size_t>(j)] > 0) c[static_cast<std::size_t>(j)] = sum[static_cast<std::size_t>(j)] / cnt[static_cast<std::size_t>(j)];
    }
    return l;
}

}  // namespace

TEST(Ncut, RecoversNoisyFlatRegionsBetterThanKMeans) {
    for (auto method : {NcutParams::Method::multiclass, NcutParams::Method::recursive}) {
        std::vector<int> truth;
        const NcutInput in = flat_regions(4, 0.3, truth);
        // Shi & Malik's neighbourhood for noisy images: with r = 1 the smooth modes of each
        // region compete with the region indicators and the relaxation blurs the answer.
        NcutParams p;
        p.k = 4;
        p.radius = 5;
        p.sigma_i = 0.3;
        p.method = method;
        const NcutResult r = normalized_cut(in, p);
        const double ari = test::adjusted_rand_index(truth, r.labels);
        EXPECT_GE(ari, 0.95) << (method == NcutParams::Method::multiclass ? "multiclass" : "recursive");
        // The same graph, k-means labels on the values alone: a worse (higher) Ncut.
        std::vector<int> node_of_pixel;
        double si = 0, sx = 0;
        const auto w = ncut_affinity(in, p, node_of_pixel, si, sx);
        const double kmeans_ncut = ncut_value(w, kmeans_labels(in.values, 4), 4);
        EXPECT_LT(r.ncut_value, kmeans_ncut);
        EXPECT_EQ(r.segment_sizes.size(), 4u);
    }
}

TEST(Ncut, CutsTwoBlobsThroughTheBridge) {
    // Two disks joined by a thin bridge; only those pixels are valid (the rest masked).
    NcutInput in{72, 32, {}, {}};
    std::vector<int> truth;
    for (int y = 0; y < in.height; ++y)
        for (int x = 0; x < in.width; ++x) {
            const bool left = std::hypot(x - 16, y - 16) < 13, right = std::hypot(x - 55, y - 16) < 13;
            const bool bridge = x >= 28 && x <= 43 && y >= 15 && y <= 16;
            in.valid.push_back(left || right || bridge);
            in.values.push_back(1.0f);
            truth.push_back(left ? 0 : right ? 1 : -1);  // the bridge itself may go either way
        }
    for (auto method : {NcutParams::Method::multiclass, NcutParams::Method::recursive}) {
        NcutParams p;
        p.k = 2;
        p.method = method;
        const NcutResult r = normalized_cut(in, p);
        EXPECT_GE(test::adjusted_rand_index(truth, r.labels), 0.95);
        EXPECT_NE(r.labels[16 * 72 + 16], r.labels[16 * 72 + 55]) << "the blobs ended up in one segment";
        EXPECT_EQ(r.labels[0], -1);
    }
}

TEST(Ncut, SameSeedSameResult) {
    std::vector<int> truth;
    const NcutInput in = flat_regions(5, 0.4, truth, 11);
    NcutParams p;
    p.k = 5;
    p.seed = 42;
    EXPECT_EQ(normalized_cut(in, p).labels, normalized_cut(in, p).labels);
}

TEST(Ncut, EdgeCasesAreWellDefined) {
    std::vector<int> truth;
    NcutInput in = flat_regions(3, 0.1, truth);
    NcutParams p;
    p.k = 1;
    const NcutResult one = normalized_cut(in, p);
    EXPECT_EQ(one.segment_sizes, std::vector<std::size_t>{in.values.size()});
    EXPECT_EQ(one.ncut_value, 0.0);

    p.k = static_cast<int>(in.values.size()) + 1;
    EXPECT_THROW(normalized_cut(in, p), InvalidParameter);
    p.k = 0;
    EXPECT_THROW(normalized_cut(in, p), InvalidParameter);

    NcutInput constant{20, 20, std::vector<float>(400, 3.0f), {}};
    p.k = 4;
    const NcutResult c = normalized_cut(constant, p);
    std::size_t total = 0;
    for (auto s : c.segment_sizes) total += s;
    EXPECT_EQ(total, 400u);

    NcutInput with_nan = constant;
    for (int i = 0; i < 400; i += 7) with_nan.values[static_cast<std::size_t>(i)] = NAN;
    const NcutResult n = normalized_cut(with_nan, p);
    EXPECT_EQ(n.invalid_pixels, 58u);
    EXPECT_EQ(n.labels[0], -1);

    NcutInput single = constant;
    single.valid.assign(400, 0);
    single.valid[123] = 1;
    p.k = 1;
    EXPECT_EQ(normalized_cut(single, p).labels[123], 0);
    p.k = 2;
    EXPECT_THROW(normalized_cut(single, p), InvalidParameter);
    single.valid.assign(400, 0);
    EXPECT_THROW(normalized_cut(single, p), InvalidParameter);  // nothing valid
}
