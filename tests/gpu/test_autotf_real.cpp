// The visibility-driven TF on every real CT/MR volume in ../shared/data, with the defaults
// (6 views, 10 iterations, s = 0.05): D_JS decreases at every iteration and ends below 0.1
// on most volumes; bins with q = 0 end with near-zero visibility; the opacity level keeps
// D_JS no worse; the default rendering is legible (mean foreground luma >= 110 of 255); a
// prior at int_u moves the visibility-weighted mean intensity towards int_u.
#include <cmath>

#include "compute/autotf/auto_tf.hpp"
#include "engine/io/volume_reader.hpp"
#include "engine/render/exposure.hpp"
#include "tests/support/gpu_env.hpp"
#include "tests/support/paths.hpp"

using namespace vistf;
using vistf::test::GpuTest;

namespace {

struct Outcome {
    NewtonResult newton;
    OpacityLevel level;
    std::vector<double> q;
    double foreground_luma = 0;  ///< of the default view as --render shows it (256 x 256 here)
};

// The command line's pipeline with its defaults (the int target unless tp says otherwise).
Outcome optimise(const gpu::Context& ctx, const VolumeRenderData& vol, const TargetParams& tp, bool render = false) {
    AutoTfParams p;
    p.target_params = tp;
    const DeviceVolume device(ctx, vol);
    AutoTfResult r = run_auto_tf(device, p);
    Outcome o{std::move(*r.newton), std::move(*r.level), std::move(r.q)};
    if (render) {
        RenderSettings s;
        s.width = s.height = 256;
        o.foreground_luma = foreground_luma({render_default_and_axis_views(device, r.tf, s, 16).view});
    }
    return o;
}

double mean_intensity_bin(const std::vector<double>& p) {
    double m = 0;
    for (std::size_t b = 0; b < p.size(); ++b) m += p[b] * static_cast<double>(b % kAutoTfIntensityBins);
    return m;
}

}  // namespace

TEST_F(GpuTest, AutoTfConvergesOnEveryRealVolume) {
    const char* volumes[] = {"ct/engine.nii.gz",          "ct/tooth.nrrd",          "ct/headsq/quarter.nhdr",
                             "ct/totalseg/example_ct_sm.nii.gz", "ct/totalseg/example_ct.nii.gz", "mr/pyradiomics/brain1_image.nrrd",
                             "mr/pyradiomics/breast1_image.nrrd", "mr/monai/anatomical.nii", "dicom/vs-seg-001-part"};
    int present = 0, below = 0;
    for (const char* name : volumes) {
        const auto path = test::shared_data(name);
        if (!std::filesystem::exists(path)) continue;
        ++present;
        const Outcome o = optimise(ctx(), prepare_volume(io::read_volume(path)), TargetParams{}, true);
        const auto& js = o.newton.js_divergence;
        ASSERT_EQ(js.size(), 11u) << name;
        for (std::size_t k = 1; k < js.size(); ++k) EXPECT_LE(js[k], js[k - 1] + 1e-9) << name << ": D_JS rose at iteration " << k;
        below += js.back() < 0.1;
        // Bins without target visibility end (almost) invisible.
        const auto p = o.newton.final_visibility.distribution();
        double off_target = 0;
        for (std::size_t b = 0; b < p.size(); ++b)
            if (o.q[b] == 0) off_target += p[b];
        EXPECT_LT(off_target, 1e-6) << name;
        // What is shown: the level never makes D_JS worse, and the picture can be read.
        EXPECT_LE(o.level.js_divergence, js.back()) << name;
        EXPECT_GE(o.foreground_luma, 110) << name << ": the default rendering is too dim";
        std::printf("%-40s D_JS %.3f -> %.3f, opacity scale %.2f -> %.3f, foreground luma %.0f\n", name, js.front(), js.back(), o.level.scale,
                    o.level.js_divergence, o.foreground_luma);
    }
    if (test::shared_data_required()) {
        EXPECT_EQ(present, 9) << "CI provides every volume of ../shared/data";
    }
    if (present == 0) GTEST_SKIP() << "skipped: ../shared/data is not present (provided in CI; see its README)";
    EXPECT_GE(below, present * 2 / 3) << below << " of " << present << " volumes end below D_JS 0.1";
}

TEST_F(GpuTest, AutoTfPriorMovesVisibilityTowardsItsIntensity) {
    const auto path = test::shared_data("ct/tooth.nrrd");
    VISTF_REQUIRE_SHARED(path);
    const VolumeRenderData vol = prepare_volume(io::read_volume(path));
    const double mean_plain = mean_intensity_bin(optimise(ctx(), vol, TargetParams{}).newton.final_visibility.distribution());
    for (const double int_u : {40.0, 200.0}) {
        TargetParams tp;
        tp.prior_intensity = int_u;
        const double mean_prior = mean_intensity_bin(optimise(ctx(), vol, tp).newton.final_visibility.distribution());
        EXPECT_LT(std::fabs(mean_prior - int_u), std::fabs(mean_plain - int_u)) << "prior at " << int_u << ": mean " << mean_prior << ", without " << mean_plain;
    }
}

TEST_F(GpuTest, AutoTfRenderingOfTheEmbeddedDefaultIsLegible) {
    const std::filesystem::path ch2 = "/usr/share/mricron/templates/ch2.nii.gz";
    if (!std::filesystem::exists(ch2)) {
        if (test::shared_data_required()) FAIL() << "CI installs mricron-data (scripts/setup.sh)";
        GTEST_SKIP() << "skipped: " << ch2 << " not installed (apt-get install mricron-data)";
    }
    const Outcome o = optimise(ctx(), prepare_volume(io::read_volume(ch2.string())), TargetParams{}, true);
    EXPECT_LT(o.level.js_divergence, 0.1);
    EXPECT_GE(o.foreground_luma, 110);
}
