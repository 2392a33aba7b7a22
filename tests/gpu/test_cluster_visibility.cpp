// The visibility per cluster (LABEL_BINS in shaders/visibility*.comp) against its C++
// reference, and the balancing of cluster opacities by Newton on D_JS (issue 35).
#include <cmath>

#include "compute/cluster/cluster_visibility.hpp"
#include "engine/util/errors.hpp"
#include "tests/support/gpu_env.hpp"
#include "tests/support/phantoms.hpp"

using namespace vistf;
using vistf::test::GpuTest;

namespace {

constexpr std::size_t kSide = 40;

// A ball (cluster 0, id 1) inside a shell (cluster 1, id 2), background (id 0) around: from
// every side the shell hides the ball.
std::vector<std::uint16_t> ball_in_shell_ids() {
    std::vector<std::uint16_t> ids(kSide * kSide * kSide, 0);
    for (std::size_t z = 0; z < kSide; ++z)
        for (std::size_t y = 0; y < kSide; ++y)
            for (std::size_t x = 0; x < kSide; ++x) {
                const double c = (kSide - 1) / 2.0;
                const double r = std::sqrt((x - c) * (x - c) + (y - c) * (y - c) + (z - c) * (z - c));
                ids[x + kSide * (y + kSide * z)] = r < 8 ? 1 : r < 16 ? 2 : 0;
            }
    return ids;
}

Volume ball_in_shell_volume(const std::vector<std::uint16_t>& ids) {
    Volume v = test::make_phantom({kSide, kSide, kSide}, ScalarType::u8, [](double, double, double) { return 0; });
    for (std::size_t i = 0; i < ids.size(); ++i) v.data[i] = static_cast<std::byte>(ids[i] * 100);
    return v;
}

std::vector<std::size_t> counts_of(const std::vector<std::uint16_t>& ids, std::size_t k) {
    std::vector<std::size_t> n(k, 0);
    for (const auto id : ids)
        if (id > 0) ++n[id - 1];
    return n;
}

}  // namespace

TEST_F(GpuTest, VisibilityPerLabelEqualsTheReference) {
    const auto ids = ball_in_shell_ids();
    const VolumeRenderData vol = prepare_volume(ball_in_shell_volume(ids));
    const DeviceVolume device(ctx(), vol);
    const std::vector<float> alpha = corrected_opacity({0.0f, 0.3f, 0.2f}, 0.5);
    using On = VisibilityParams::ReplayOn;
    for (const bool smooth : {false, true})
    for (int views : {6, 5})
        for (const bool replay : {false, true})
            for (const On on : {On::device, On::host}) {
                VisibilityParams vp;
                vp.image = 32;
                vp.views = views;
                vp.jitter = views == 5;
                vp.intensity_bins = 3;
                vp.gradient_bins = 1;
                vp.replay = replay;
                vp.replay_on = on;
                GpuVisibility gv(device, vp, LabelBins{&ids, smooth});
                const VisibilityBins reference = visibility_reference(vol, alpha, gv.views(), LabelBins{&ids, smooth});
                for (int pass = 0; pass < 2; ++pass) {  // the first records the runs, the second replays them
                    const VisibilityBins g = gv.compute(alpha);
                    const double tol = exact_driver() ? 0.0 : 1e-4;
                    for (std::size_t b = 0; b < 3; ++b) {
                        EXPECT_NEAR(g.e[b], reference.e[b], tol * reference.e[b]) << views << " views, replay " << replay << ", smooth " << smooth << ", bin " << b;
                        EXPECT_NEAR(g.vis[b], reference.vis[b], tol * reference.vis[b]) << views << " views, replay " << replay << ", smooth " << smooth << ", bin " << b;
                    }
                }
                EXPECT_GT(reference.vis[1], 0.0) << "the ball is seen through the shell";
                EXPECT_GT(reference.vis[2], reference.vis[1]) << "the shell hides the ball";
            }
}

TEST_F(GpuTest, VisibilityPerLabelCountsEachSampleInItsLabelNotAnInterpolation) {
    // Ids 1 and 5 alternating every voxel along x: an interpolation of the ids would put
    // samples in bins 2..4; each rule must keep them in 1 and 5, as the reference does.
    std::vector<std::uint16_t> ids(kSide * kSide * kSide);
    for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = (i % kSide) % 2 ? 5 : 1;
    const VolumeRenderData vol = prepare_volume(test::make_phantom({kSide, kSide, kSide}, ScalarType::u8, [](double, double, double) { return 50; }));
    VisibilityParams vp;
    vp.image = 16;
    vp.views = 5;  // oblique: samples fall between voxels
    vp.intensity_bins = 6;
    vp.gradient_bins = 1;
    const DeviceVolume device(ctx(), vol);
    const std::vector<float> none(6, 0.0f);  // all transparent: e counts samples
    for (const bool smooth : {false, true}) {
        GpuVisibility gv(device, vp, LabelBins{&ids, smooth});
        const VisibilityBins g = gv.compute(none), c = visibility_reference(vol, none, gv.views(), LabelBins{&ids, smooth});
        for (const std::size_t b : {0u, 2u, 3u, 4u}) EXPECT_EQ(g.e[b], 0.0) << "bin " << b << ", smooth " << smooth;
        EXPECT_GT(g.e[1], 0.0);
        EXPECT_NEAR(g.e[1] / g.e[5], 1.0, 0.1) << "smooth " << smooth;
        for (std::size_t b = 0; b < 6; ++b) EXPECT_NEAR(g.e[b], c.e[b], exact_driver() ? 0.0 : 1e-4 * c.e[b]) << "bin " << b << ", smooth " << smooth;
    }
}

TEST_F(GpuTest, BalancingClusterOpacitiesLowersJsAndShowsTheHiddenBall) {
    const auto ids = ball_in_shell_ids();
    const VolumeRenderData vol = prepare_volume(ball_in_shell_volume(ids));
    const DeviceVolume device(ctx(), vol);
    ClusterVisibilityParams p;
    p.visibility.image = 32;
    const auto counts = counts_of(ids, 2);
    // Eq. 4.11 would make the bright outer shell the most opaque: start there.
    const ClusterVisibilityResult r = balance_cluster_visibility(device, ids, counts, {0.05f, 0.5f}, p);
    ASSERT_EQ(r.opacity.size(), 2u);
    ASSERT_EQ(r.js_divergence.size(), 12u) << "the opacities as given, then Newton's start and its 10 iterations";
    EXPECT_LT(r.js_after(), 0.5 * r.js_before()) << "Newton on D_JS should lower it";
    EXPECT_LT(r.share_before[0], 0.2) << "the shell hid the ball at first";
    EXPECT_GT(r.share_after[0], 0.35) << "the ball should get near its half of the visibility";
    EXPECT_LT(r.opacity[1], 0.5f) << "the shell is made more transparent";
    EXPECT_NEAR(r.target[0], 0.5, 1e-12);
}

TEST_F(GpuTest, BeforeIsTheGivenOpacitiesEvenWhenAClusterGetsNoShare) {
    // With the ball under the size floor, Newton hides it from its first evaluation on; the
    // shares and D_JS "before" must still be those of the opacities as given, as eq411 reports.
    const auto ids = ball_in_shell_ids();
    const VolumeRenderData vol = prepare_volume(ball_in_shell_volume(ids));
    const DeviceVolume device(ctx(), vol);
    ClusterVisibilityParams p;
    p.visibility.image = 32;
    p.size_floor = 0.5;
    const auto counts = counts_of(ids, 2);
    const ClusterVisibilityResult balanced = balance_cluster_visibility(device, ids, counts, {0.3f, 0.1f}, p);
    p.newton.iterations = 0;
    const ClusterVisibilityResult given = balance_cluster_visibility(device, ids, counts, {0.3f, 0.1f}, p);
    EXPECT_EQ(balanced.js_before(), given.js_before());
    EXPECT_EQ(balanced.share_before, given.share_before);
    EXPECT_GT(given.share_before[0], 0.0) << "the ball is seen with its given opacity";
    EXPECT_EQ(balanced.share_after[0], 0.0) << "without a share Newton hides it";
    EXPECT_EQ(given.opacity, (std::vector<float>{0.3f, 0.1f}));
}

TEST(ClusterTarget, UniformSizeAndWeightsWithTheSizeFloor) {
    ClusterVisibilityParams p;
    p.size_floor = 0.01;
    const std::vector<std::size_t> counts{1000, 3000, 5};  // the last is under 1%
    EXPECT_EQ(cluster_target(counts, p), (std::vector<double>{0, 0.5, 0.5, 0}));
    p.importance = "size";
    const auto q = cluster_target(counts, p);
    EXPECT_DOUBLE_EQ(q[1], 0.25);
    EXPECT_DOUBLE_EQ(q[2], 0.75);
    EXPECT_EQ(q[3], 0.0);
    p.importance = "weights";
    p.weights = {1, 0, 3};
    p.size_floor = 0;
    EXPECT_EQ(cluster_target(counts, p), (std::vector<double>{0, 0.25, 0, 0.75}));
    p.weights = {1, 2};
    EXPECT_THROW(cluster_target(counts, p), UsageError) << "weights given in a call name the parameter";
    p.weights_source = "w.json";
    EXPECT_THROW(cluster_target(counts, p), InputError) << "weights from a file name the file";
    p.weights_source = "importance";
    p.weights = {0, 0, 0};
    EXPECT_THROW(cluster_target(counts, p), InvalidParameter);
    p.importance = "loudest";
    EXPECT_THROW(cluster_target(counts, p), InvalidParameter);
}
