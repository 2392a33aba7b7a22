// shaders/visibility.comp (and its record/replay twins) against visibility_reference: per bin
// (relative 1e-4) on axis and oblique, jittered views, phantoms and real data; bit-for-bit
// determinism; replay equal to marching; the sums through a slab.
#include <cmath>
#include <random>

#include "compute/autotf/optimize.hpp"
#include "compute/visibility/visibility.hpp"
#include "engine/io/volume_reader.hpp"
#include "tests/support/gpu_env.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/phantoms.hpp"

using namespace vistf;
using vistf::test::GpuTest;

namespace {

// The distributions the optimisation uses: totals, and the L1 distance between p and p_ref.
// `exact`: lavapipe, where the fixed-point sums equal the reference's bit for bit.
void expect_distributions_match(const VisibilityBins& gpu, const VisibilityBins& cpu, const std::string& what, bool exact) {
    double ge = 0, ce = 0;
    for (std::size_t b = 0; b < cpu.e.size(); ++b) { ge += gpu.e[b]; ce += cpu.e[b]; }
    EXPECT_NEAR(ge, ce, exact ? 0.0 : 1e-5 * ce) << what << ": the GPU took other samples than the reference";
    EXPECT_NEAR(gpu.total_vis(), cpu.total_vis(), exact ? 0.0 : 1e-4 * cpu.total_vis()) << what;
    const auto pg = gpu.distribution(), pc = cpu.distribution();
    double l1 = 0;
    for (std::size_t b = 0; b < pc.size(); ++b) l1 += std::fabs(pg[b] - pc[b]);
    EXPECT_LT(l1, 1e-3) << what << ": L1 distance between the visibility distributions";
}

void expect_bins_match(const VisibilityBins& gpu, const VisibilityBins& cpu, const std::string& what, bool exact) {
    ASSERT_EQ(gpu.vis.size(), cpu.vis.size());
    std::size_t bad = 0, worst = 0;
    double worst_rel = 0;
    for (std::size_t b = 0; b < cpu.vis.size(); ++b)
        for (const auto* pair : {&gpu.vis, &gpu.e}) {
            const double g = (*pair)[b], c = (pair == &gpu.vis ? cpu.vis : cpu.e)[b];
            // Exact on lavapipe; else relative 1e-4, with a floor of one fixed-point unit per thousand samples.
            const double tol = exact ? 0.0 : 1e-4 * std::fabs(c) + 1e-4;
            if (std::fabs(g - c) > tol) ++bad;
            const double rel = std::fabs(g - c) / std::max(std::fabs(c), 1e-9);
            if (rel > worst_rel && std::fabs(g - c) > 1e-4) { worst_rel = rel; worst = b; }
        }
    EXPECT_EQ(bad, 0u) << what << ": " << bad << " bin sums differ; worst relative " << worst_rel << " at bin " << worst << " (vis gpu "
                       << gpu.vis[worst] << " cpu " << cpu.vis[worst] << ", e gpu " << gpu.e[worst] << " cpu " << cpu.e[worst] << ")";
    EXPECT_GT(cpu.total_vis(), 0.0) << what;
}

// A volume of one value (so one bin) and visibility over 4 x 1 bins at `image` rays per side.
Volume uniform_phantom(std::array<std::size_t, 3> dims) {
    return test::make_phantom(dims, ScalarType::u8, [](double, double, double) { return 77; });
}
VisibilityParams one_bin_params(std::uint32_t image) {
    VisibilityParams vp;
    vp.image = image;
    vp.intensity_bins = 4;
    vp.gradient_bins = 1;
    return vp;
}

}  // namespace

TEST_F(GpuTest, VisibilityMatchesReferenceOnPhantoms) {
    for (const Volume& v : {test::sphere_phantom(), test::shells_phantom()}) {
        const VolumeRenderData vol = prepare_volume(v);
        VisibilityParams vp;
        vp.image = 48;
        for (int views : {6, 5}) {
            vp.views = views;
            vp.jitter = views == 5;
            GpuVisibility gv(ctx(), vol, vp);
            const auto alpha = corrected_opacity(test::random_opacity(256 * 16, 3), vp.step);
            const VisibilityBins g = gv.compute(alpha), c = visibility_reference(vol, alpha, gv.views());
            expect_distributions_match(g, c, std::to_string(views) + " views", exact_driver());
            expect_bins_match(g, c, std::to_string(views) + " views", exact_driver());
        }
    }
}

TEST_F(GpuTest, VisibilityMatchesReferenceOnRealData) {
    const auto path = test::shared_data("ct/engine.nii.gz");
    VISTF_REQUIRE_SHARED(path);
    const VolumeRenderData vol = prepare_volume(io::read_volume(path));
    VisibilityParams vp;
    vp.image = 96;
    GpuVisibility gv(ctx(), vol, vp);
    const auto alpha = corrected_opacity(test::random_opacity(256 * 16, 9), vp.step);
    const VisibilityBins g = gv.compute(alpha), c = visibility_reference(vol, alpha, gv.views());
    expect_distributions_match(g, c, "engine", exact_driver());
    expect_bins_match(g, c, "engine, 6 views", exact_driver());
    vp.views = 7;  // oblique views, jittered
    vp.jitter = true;
    vp.image = 64;
    GpuVisibility oblique(ctx(), vol, vp);
    const VisibilityBins go = oblique.compute(alpha), co = visibility_reference(vol, alpha, oblique.views());
    expect_bins_match(go, co, "engine, 7 oblique views", exact_driver());
}

TEST_F(GpuTest, VisibilityIsDeterministicBitForBit) {
    const VolumeRenderData vol = prepare_volume(test::sphere_phantom());
    VisibilityParams vp;
    vp.image = 64;
    GpuVisibility gv(ctx(), vol, vp);
    const auto alpha = corrected_opacity(test::random_opacity(256 * 16, 5), vp.step);
    const VisibilityBins a = gv.compute(alpha), b = gv.compute(alpha);
    EXPECT_EQ(a.vis, b.vis);
    EXPECT_EQ(a.e, b.e);
}

TEST_F(GpuTest, ReplayOfRecordedRunsEqualsMarchingBitForBit) {
    // visibility_runs.comp + visibility_replay.comp, and the host's replay of the same runs
    // (host_replay.hpp), against visibility.comp: the same samples and fixed-point values,
    // summed per run instead of per sample.
    using On = VisibilityParams::ReplayOn;
    const VolumeRenderData vol = prepare_volume(test::shells_phantom());
    for (const On on : {On::device, On::host}) {
        const char* where = on == On::host ? "host" : "device";
        for (int views : {6, 5})
            for (double et : {1.0, 0.9}) {
                VisibilityParams vp;
                vp.image = 40;
                vp.views = views;
                vp.jitter = views == 5;
                vp.early_termination = et;
                vp.replay = false;
                GpuVisibility march(ctx(), vol, vp);
                vp.replay = true;
                vp.replay_on = on;
                GpuVisibility replay(ctx(), vol, vp);
                // The first call records the runs and accumulates on the way; later calls replay.
                for (std::uint32_t seed : {2u, 8u, 11u}) {
                    const auto alpha = corrected_opacity(test::random_opacity(256 * 16, seed), vp.step);
                    const VisibilityBins a = march.compute(alpha), b = replay.compute(alpha);
                    EXPECT_EQ(a.vis, b.vis) << where << ", " << views << " views, early termination " << et;
                    EXPECT_EQ(a.e, b.e) << where << ", " << views << " views, early termination " << et;
                }
                EXPECT_EQ(march.recorded_runs(), 0u);
                EXPECT_GT(replay.recorded_runs(), 0u);
                EXPECT_EQ(replay.replays_on_host(), on == On::host);
            }
        // Runs split over several buffers (chunks of views), as large volumes need.
        VisibilityParams vp;
        vp.image = 40;
        vp.replay = false;
        GpuVisibility march(ctx(), vol, vp);
        vp.replay = true;
        vp.replay_on = on;
        vp.run_buffer_bytes = 300 * 1024;  // about one view per buffer
        GpuVisibility chunked(ctx(), vol, vp);
        for (std::uint32_t seed : {4u, 5u}) {
            const auto alpha = corrected_opacity(test::random_opacity(256 * 16, seed), vp.step);
            const VisibilityBins a = march.compute(alpha), b = chunked.compute(alpha);
            EXPECT_EQ(a.vis, b.vis) << where;
            EXPECT_EQ(a.e, b.e) << where;
        }
        EXPECT_GT(chunked.run_chunks(), 1u);
    }
}

TEST_F(GpuTest, ReplayRunsOnTheHostWithACpuDriverOnly) {
    // automatic: the host's threads where the device is a CPU driver, the shader elsewhere.
    VisibilityParams vp;
    vp.image = 16;
    const VolumeRenderData vol = prepare_volume(test::shells_phantom());
    GpuVisibility gv(ctx(), vol, vp);
    gv.compute(corrected_opacity(test::random_opacity(256 * 16, 3), vp.step));
    EXPECT_EQ(gv.replays_on_host(), ctx().is_cpu_device());
}

TEST_F(GpuTest, VisibilityThroughASlabSumsAnalytically) {
    // One bin, constant opacity: along a ray of n samples, vis = 1 - (1 - a)^n and
    // e = sum_k (1 - a)^k = vis / a.
    const VolumeRenderData vol = prepare_volume(uniform_phantom({8, 8, 40}));
    GpuVisibility gv(ctx(), vol, one_bin_params(16));
    const float a = 0.05f;
    const std::vector<float> alpha(4, a);  // already step-corrected
    const VisibilityBins bins = gv.compute(alpha);
    const std::size_t bin = std::find_if(bins.vis.begin(), bins.vis.end(), [](double x) { return x > 0; }) - bins.vis.begin();
    ASSERT_LT(bin, bins.vis.size());
    EXPECT_GT(bins.e[bin], 0.0);
    const VisibilityBins ref = visibility_reference(vol, alpha, gv.views());
    EXPECT_NEAR(bins.vis[bin], ref.vis[bin], reference_tolerance(1e-4) * ref.vis[bin]);
}

TEST_F(GpuTest, VisibilityOfACubeFollowsTheGeometricSeries) {
    // A 16 mm cube seen along the axes: every ray that hits it takes the same n samples, so
    // e = R (1 - (1 - a)^n) / a for R rays. The ratio of e at two opacities does not depend
    // on R: it must equal the formula's for one n near 16 mm / 0.5 voxel.
    const VolumeRenderData vol = prepare_volume(uniform_phantom({16, 16, 16}));
    GpuVisibility gv(ctx(), vol, one_bin_params(20));
    auto total_e = [&](float a) {
        const VisibilityBins b = gv.compute(std::vector<float>(4, a));
        double e = 0;
        for (double x : b.e) e += x;
        return e;
    };
    const double a1 = 0.02, a2 = 0.1;
    const double ratio = total_e(static_cast<float>(a1)) / total_e(static_cast<float>(a2));
    auto series = [](double a, int n) { return (1 - std::pow(1 - a, n)) / a; };
    int best_n = 0;
    double best = 1e9;
    for (int n = 1; n <= 100; ++n)
        if (std::fabs(series(a1, n) / series(a2, n) - ratio) < best) {
            best = std::fabs(series(a1, n) / series(a2, n) - ratio);
            best_n = n;
        }
    EXPECT_GE(best_n, 31);
    EXPECT_LE(best_n, 33);
    EXPECT_LT(best, 1e-4 * ratio) << "ratio " << ratio << " matches n = " << best_n << " only to " << best;
}

TEST_F(GpuTest, NewtonLowersTheDivergenceWithGpuVisibility) {
    const Volume v = test::shells_phantom();
    const VolumeRenderData vol = prepare_volume(v);
    VisibilityParams vp;
    vp.image = 48;
    GpuVisibility gv(ctx(), vol, vp);
    // Target: half the visibility on the inner shell's bins, half on the outer shell's.
    std::vector<double> q(256 * 16, 0.0);
    const std::vector<float> probe(256 * 16, 0.05f);
    const VisibilityBins seen = gv.compute(probe);
    for (std::size_t b = 0; b < q.size(); ++b)
        if (seen.e[b] > 0 && (b % 256) > 64) q[b] = seen.e[b];
    double s = 0;
    for (double x : q) s += x;
    ASSERT_GT(s, 0.0);
    for (double& x : q) x /= s;
    std::vector<float> init(q.size());
    for (std::size_t b = 0; b < init.size(); ++b) init[b] = 0.5f * ((b % 256) + 0.5f) / 256.0f;
    NewtonParams np;
    const auto r = optimize_opacity([&](const std::vector<float>& a) { return gv.compute(a); }, init, q, vp.step, np);
    ASSERT_EQ(r.js_divergence.size(), 11u);
    EXPECT_LT(r.js_divergence.back(), r.js_divergence.front());
    for (std::size_t k = 1; k < r.js_divergence.size(); ++k) EXPECT_LE(r.js_divergence[k], r.js_divergence[k - 1] + 1e-3) << "iteration " << k;
    double hidden = 0;
    for (std::size_t b = 0; b < q.size(); ++b)
        if (q[b] == 0) hidden += r.final_visibility.vis[b];
    EXPECT_LT(hidden, 1e-9 * r.final_visibility.total_vis() + 1e-9) << "bins with q = 0 must end invisible";
}

TEST_F(GpuTest, ManyViewsRecordTheirRayHeadsInGroups) {
    // 130 views whose ray heads do not fit one buffer together (the --views 130 case of a
    // 512 x 512 series against a 128 MiB storage-buffer limit, scaled down): the first pass
    // records them in groups, composites every view, and replays to the marching sums.
    const VolumeRenderData vol = prepare_volume(test::shells_phantom());
    VisibilityParams vp;
    vp.views = 130;
    vp.image = 24;
    vp.replay = false;
    GpuVisibility march(ctx(), vol, vp);
    vp.replay = true;
    // Buffers of 144 KiB: the first pass's heads in groups of 64 views (3 groups), whose runs
    // then overflow and are recorded again in chunks of a few views each.
    vp.run_buffer_bytes = 24 * 24 * 4 * 64;
    for (const auto on : {VisibilityParams::ReplayOn::device, VisibilityParams::ReplayOn::host}) {
        vp.replay_on = on;
        GpuVisibility grouped(ctx(), vol, vp);
        for (std::uint32_t seed : {6u, 7u}) {  // the first call records, the second replays
            const auto alpha = corrected_opacity(test::random_opacity(256 * 16, seed), vp.step);
            const VisibilityBins a = march.compute(alpha), b = grouped.compute(alpha);
            EXPECT_EQ(a.e, b.e) << "seed " << seed;
            EXPECT_EQ(a.vis, b.vis) << "seed " << seed;
        }
        EXPECT_GT(grouped.run_chunks(), 3u);
        EXPECT_GT(grouped.recorded_runs(), 0u);
    }
}
