// The auto-TF pipeline call below the front ends: stages reported in order with fractions in
// [0, 1], cancellation between Newton evaluations, parameters checked before any work, and
// the same result as assembling the steps by hand.
#include <string>
#include <vector>

#include "compute/autotf/auto_tf.hpp"
#include "compute/autotf/diagnostics.hpp"
#include "engine/render/text.hpp"
#include "compute/visibility/visibility.hpp"
#include "tests/support/gpu_env.hpp"
#include "tests/support/phantoms.hpp"

using namespace vistf;
using vistf::test::GpuTest;

namespace {

struct Recorder : Progress {
    mutable std::vector<std::pair<std::string, double>> reports;
    int cancel_after_newton = -1;  ///< cancel once this many "newton" reports came in (-1: never)
    void report(std::string_view stage, double fraction) const override { reports.emplace_back(std::string(stage), fraction); }
    bool cancelled() const override {
        if (cancel_after_newton < 0) return false;
        int n = 0;
        for (const auto& r : reports) n += r.first == "newton";
        return n >= cancel_after_newton;
    }
};

AutoTfParams small_params() {
    AutoTfParams p;
    p.newton.iterations = 3;
    p.color.segments = 3;
    return p;
}

}  // namespace

TEST_F(GpuTest, AutoTfPipelineReportsItsStagesInOrder) {
    const VolumeRenderData vol = prepare_volume(test::shells_phantom());
    Recorder rec;
    const AutoTfResult r = run_auto_tf(DeviceVolume(ctx(), vol), small_params(), rec);
    std::vector<std::string> order;
    for (const auto& [stage, fraction] : rec.reports) {
        EXPECT_GE(fraction, 0.0) << stage;
        EXPECT_LE(fraction, 1.0) << stage;
        if (order.empty() || order.back() != stage) order.push_back(stage);
    }
    EXPECT_EQ(order, (std::vector<std::string>{"histogram", "visibility", "newton", "opacity level", "colour"}));
    int newton_reports = 0;
    for (const auto& rep : rec.reports) newton_reports += rep.first == "newton";
    EXPECT_EQ(newton_reports, 4);  // the initial evaluation and one per iteration
    ASSERT_TRUE(r.newton);
    EXPECT_EQ(r.js_divergence().size(), 4u);
    EXPECT_EQ(r.tf.rgba.size(), std::size_t{kAutoTfIntensityBins} * kAutoTfGradientBins);
    EXPECT_EQ(r.tf.provenance["parameters"]["target"], "int");
    const AutoTfDiagnostics d = auto_tf_diagnostics(r);
    EXPECT_TRUE(d.visibility && d.convergence);
    // Two pixels per bin, and with a font the axes' margins (52 left, 10 right).
    EXPECT_EQ(d.histogram.width, 2 * kAutoTfIntensityBins + (has_font() ? 62u : 0u));
}

TEST_F(GpuTest, AutoTfPipelineEqualsTheStepsByHand) {
    const VolumeRenderData vol = prepare_volume(test::shells_phantom());
    const AutoTfParams p = small_params();
    const AutoTfResult r = run_auto_tf(DeviceVolume(ctx(), vol), p);
    const IgmHistogram occ = igm_histogram_gpu(ctx(), vol, kAutoTfIntensityBins, kAutoTfGradientBins);
    const std::vector<double> q = target_visibility(occ.counts, kAutoTfIntensityBins, p.target_params);
    GpuVisibility gv(ctx(), vol, p.visibility);
    const auto observe = [&](const std::vector<float>& a) { return gv.compute(a); };
    const NewtonResult n = optimize_opacity(observe, proportional_opacity(occ.counts, kAutoTfIntensityBins, false), q, p.visibility.step, p.newton);
    const OpacityLevel level = choose_opacity_level(observe, n, q, p.visibility.step, p.opacity_scale);
    EXPECT_EQ(r.q, q);
    EXPECT_EQ(r.js_divergence(), n.js_divergence);
    ASSERT_TRUE(r.level);
    EXPECT_EQ(r.level->scale, level.scale);
    EXPECT_EQ(r.opacity, level.opacity);
    EXPECT_EQ(r.js_divergence_shown(), level.js_divergence);
    EXPECT_LE(r.js_divergence_shown(), n.js_divergence.back());
    // With the level fixed at 1 the TF is Newton's own.
    AutoTfParams newton_only = p;
    newton_only.opacity_scale = 1;
    const AutoTfResult r1 = run_auto_tf(DeviceVolume(ctx(), vol), newton_only);
    EXPECT_EQ(r1.opacity, n.opacity);
    EXPECT_EQ(r1.js_divergence_shown(), n.js_divergence.back());
}

TEST_F(GpuTest, AutoTfPipelineStopsWhenCancelled) {
    const VolumeRenderData vol = prepare_volume(test::shells_phantom());
    Recorder rec;
    rec.cancel_after_newton = 2;
    AutoTfParams p = small_params();
    p.newton.iterations = 50;
    EXPECT_THROW(run_auto_tf(DeviceVolume(ctx(), vol), p, rec), Cancelled);
    int newton_reports = 0;
    for (const auto& rep : rec.reports) {
        newton_reports += rep.first == "newton";
        EXPECT_NE(rep.first, "colour") << "work went on after the cancel";
    }
    EXPECT_EQ(newton_reports, 2);
}

TEST_F(GpuTest, AutoTfPipelineRejectsParametersBeforeWork) {
    const VolumeRenderData vol = prepare_volume(test::shells_phantom());
    Recorder rec;
    AutoTfParams p = small_params();
    p.visibility.views = 0;
    try {
        run_auto_tf(DeviceVolume(ctx(), vol), p, rec);
        FAIL() << "views = 0 was accepted";
    } catch (const InvalidParameter& e) {
        EXPECT_EQ(e.name(), "views");
        EXPECT_EQ(e.value(), "0");
        EXPECT_EQ(e.range(), "1..1000");
    }
    EXPECT_TRUE(rec.reports.empty());
    p = small_params();
    p.target = "brightest";
    EXPECT_THROW(run_auto_tf(DeviceVolume(ctx(), vol), p, rec), InvalidParameter);
    p = small_params();
    p.newton.step = -1;
    EXPECT_THROW(run_auto_tf_comparison(DeviceVolume(ctx(), vol), p, 64, rec), InvalidParameter);
    p = small_params();
    p.opacity_scale = 0.5;
    try {
        run_auto_tf(DeviceVolume(ctx(), vol), p, rec);
        FAIL() << "opacity scale 0.5 was accepted";
    } catch (const InvalidParameter& e) {
        EXPECT_EQ(e.name(), "opacity-scale");
    }
    EXPECT_TRUE(rec.reports.empty());
}

TEST_F(GpuTest, AutoTfComparisonHasTheSixVariantsInOrder) {
    const VolumeRenderData vol = prepare_volume(test::shells_phantom());
    AutoTfParams p = small_params();
    p.newton.iterations = 1;
    const AutoTfComparison c = run_auto_tf_comparison(DeviceVolume(ctx(), vol), p, 64);
    ASSERT_EQ(c.variants.size(), 6u);
    for (std::size_t i = 0; i < 6; ++i) {
        EXPECT_EQ(c.variants[i].target, kAutoTfComparisonTargets[i]);
        EXPECT_EQ(c.variants[i].js_divergence.empty(), i >= 4) << c.variants[i].target;
        EXPECT_EQ(c.variants[i].image.width, 64u);
    }
    // The int variant's divergence to the int target is that of what it shows: its last D_JS,
    // or lower where the opacity level was raised.
    EXPECT_LE(c.variants[0].js_divergence_to_int_target, c.variants[0].js_divergence.back() + 1e-12);
    if (c.variants[0].opacity_scale == 1) EXPECT_NEAR(c.variants[0].js_divergence_to_int_target, c.variants[0].js_divergence.back(), 1e-12);
    EXPECT_EQ(c.sheet.width, 3 * 64 + 4 * 4);
}

TEST_F(GpuTest, AutoTfAndItsRenderingUploadTheVolumeOncePerLayout) {
    const VolumeRenderData vol = prepare_volume(test::shells_phantom());
    const DeviceVolume volume(ctx(), vol);
    const AutoTfResult r = run_auto_tf(volume, small_params());
    EXPECT_EQ(volume.uploads(), 1);  // both histograms and the visibility read the same images
    const TfRenderings images = render_default_and_axis_views(volume, r.tf, RenderSettings{}, 64);
    EXPECT_EQ(volume.uploads(), 2);  // plus the renderer's layout
    EXPECT_EQ(images.sheet.width, 3 * 64 + 4 * 4);
    // The shared images give what a private upload gives.
    EXPECT_EQ(igm_histogram_gpu(volume, 256, 16).counts, igm_histogram_gpu(ctx(), vol, 256, 16).counts);
    EXPECT_EQ(igm_histogram_gpu(volume, 256, 16).counts, igm_histogram_reference(vol, 256, 16).counts);
}
