// The presets show the anatomy they are named for on real scans (issue 15): what a preset
// renders is compared with the projection of a mask of that anatomy, rendered under the
// same camera by a TF that is opaque exactly on the mask. "Covered": the share of the mask's
// projection the preset shows; "spill": what the preset shows outside it, relative to the
// mask's projection.
#include "engine/io/volume_reader.hpp"
#include "engine/render/gpu_renderer.hpp"
#include "engine/tf/presets.hpp"
#include "tests/support/gpu_env.hpp"
#include "tests/support/paths.hpp"

using namespace vistf;
using vistf::test::GpuTest;

namespace {

// Opaque white on values in [lo, hi], transparent elsewhere, over `domain`.
TransferFunction mask_tf(double lo, double hi, std::array<double, 2> domain) {
    TransferFunction tf;
    tf.intensity_bins = 4096;
    tf.intensity_domain = domain;
    for (std::uint32_t i = 0; i < tf.intensity_bins; ++i) {
        const double v = domain[0] + (i + 0.5) * (domain[1] - domain[0]) / tf.intensity_bins;
        tf.rgba.push_back(v >= lo && v <= hi ? std::array<float, 4>{1, 1, 1, 1} : std::array<float, 4>{0, 0, 0, 0});
    }
    return tf;
}

std::vector<bool> foreground(const gpu::Context& ctx, const Volume& v, const TransferFunction& tf, const std::string& view, float alpha) {
    const VolumeRenderData vol = prepare_volume(v, tf.gradient_max);
    RenderSettings s;
    s.width = s.height = 96;
    s.background = {0, 0, 0, 0};
    s.jitter = false;
    const TfRenderData tfd = prepare_tf(tf, vol, s.step);
    CameraSpec cam;
    cam.axis_view = view;
    GpuRenderer r(ctx, vol);
    r.set_transfer_function(tfd);
    const RgbaImage img = r.render(make_render_params(make_camera(cam, vol.extent), s, vol, tfd));
    std::vector<bool> fg(std::size_t{img.width} * img.height);
    for (std::size_t p = 0; p < fg.size(); ++p) fg[p] = img.rgba[4 * p + 3] > alpha;
    return fg;
}

struct Overlap {
    double covered = 0, spill = 0;
};

Overlap overlap(const std::vector<bool>& shown, const std::vector<bool>& mask) {
    double m = 0, both = 0, outside = 0;
    for (std::size_t p = 0; p < mask.size(); ++p) {
        m += mask[p];
        both += mask[p] && shown[p];
        outside += shown[p] && !mask[p];
    }
    return {m > 0 ? both / m : 0, m > 0 ? outside / m : 1};
}

}  // namespace

TEST_F(GpuTest, CtPresetsShowTheirTissueOnAHounsfieldScan) {
    const auto path = test::shared_data("ct/totalseg/example_ct.nii.gz");
    VISTF_REQUIRE_SHARED(path);
    const Volume v = io::read_volume(path);
    const std::array<double, 2> hu{-1024, 3071};
    struct Case {
        std::string preset;
        double lo, hi, min_covered, max_spill;
        float shown;  ///< the opacity that counts as shown: soft tissue is meant to be translucent
    };
    for (const Case& c : {Case{"ct-bone", 200, 3071, 0.85, 0.1, 0.2f}, Case{"ct-soft-tissue", -300, 3071, 0.85, 0.1, 0.1f}}) {
        const TransferFunction tf = *fit_preset(c.preset, v);
        ASSERT_EQ(tf.provenance["fit"]["units"], "hounsfield") << c.preset;
        for (const std::string view : {"+y", "+x"}) {
            const Overlap o = overlap(foreground(ctx(), v, tf, view, c.shown), foreground(ctx(), v, mask_tf(c.lo, c.hi, hu), view, 0.5f));
            std::printf("%s %s: covers %.3f of the projection of %g..%g HU, spill %.3f\n", c.preset.c_str(), view.c_str(), o.covered, c.lo, c.hi, o.spill);
            EXPECT_GE(o.covered, c.min_covered) << c.preset << " " << view;
            EXPECT_LE(o.spill, c.max_spill) << c.preset << " " << view;
        }
    }
    // The range form (the old behaviour) is what the issue saw: bone mostly missing.
    const TransferFunction range = *fit_preset("ct-bone", v, TfUnits::range);
    const Overlap o = overlap(foreground(ctx(), v, range, "+y", 0.2f), foreground(ctx(), v, mask_tf(200, 3071, hu), "+y", 0.5f));
    std::printf("ct-bone in fractions of the range: covers %.3f\n", o.covered);
    EXPECT_LT(o.covered, 0.5);
}

TEST_F(GpuTest, MrBrainShowsTheBrainOfAT1Head) {
    const std::filesystem::path head("/usr/share/mricron/templates/ch2.nii.gz"), brain("/usr/share/mricron/templates/ch2bet.nii.gz");
    if (!std::filesystem::exists(head) || !std::filesystem::exists(brain))
        GTEST_SKIP() << "skipped: " << head << " and ch2bet need the mricron-data package (scripts/setup.sh installs it)";
    const Volume v = io::read_volume(head);
    const Volume mask = io::read_volume(brain);
    const TransferFunction tf = *fit_preset("mr-brain", v);
    ASSERT_EQ(tf.provenance["fit"]["units"], "foreground_percentiles");
    for (const std::string view : {"+x", "-y", "+z"}) {
        const Overlap o = overlap(foreground(ctx(), v, tf, view, 0.2f), foreground(ctx(), mask, mask_tf(0.5, 1e9, {0, 255}), view, 0.5f));
        std::printf("mr-brain %s: covers %.3f of the brain's projection, spill %.3f\n", view.c_str(), o.covered, o.spill);
        EXPECT_GE(o.covered, 0.8) << view;
        EXPECT_LE(o.spill, 0.3) << view;  // the brain stem and cerebellum below the mask
    }
    // mr-head shows the head: the brain's projection lies inside what it shows.
    const TransferFunction head_tf = *fit_preset("mr-head", v);
    const Overlap h = overlap(foreground(ctx(), v, head_tf, "-y", 0.2f), foreground(ctx(), mask, mask_tf(0.5, 1e9, {0, 255}), "-y", 0.5f));
    EXPECT_GE(h.covered, 0.98);
    EXPECT_GE(h.spill, 0.3);  // and the scalp and neck around it
}
