// Voxels without data on the device: the ray caster skips samples whose nearest voxel has
// none, the visibility kernels (march and replay) put them in no bin, the IGM histogram does
// not count them; each equal to its C++ reference.
#include <cmath>
#include <random>

#include "compute/histogram/igm_histogram.hpp"
#include "compute/visibility/visibility.hpp"
#include "engine/render/gpu_renderer.hpp"
#include "engine/render/reference_renderer.hpp"
#include "tests/support/gpu_env.hpp"
#include "tests/support/image_compare.hpp"
#include "tests/support/no_data_phantom.hpp"
#include "tests/support/phantoms.hpp"

using namespace vistf;
using vistf::test::GpuTest;

namespace {

// Opaque white wherever there is data, whatever its value.
TransferFunction opaque_tf() {
    TransferFunction tf;
    tf.intensity_bins = 16;
    tf.rgba.assign(16, {1.0f, 1.0f, 1.0f, 0.9f});
    return tf;
}

}  // namespace

TEST_F(GpuTest, SamplesWithoutDataAreTransparent) {
    // Left half NaN: seen along z, the left half of the image is background, the right opaque.
    const Volume v = test::float_ramp_with_holes({32, 24, 20}, [](std::size_t x, std::size_t, std::size_t) { return x < 16; });
    const VolumeRenderData vol = prepare_volume(v);
    RenderSettings s;
    s.width = 64;
    s.height = 48;
    s.jitter = false;
    const TfRenderData tfd = prepare_tf(opaque_tf(), vol, s.step);
    CameraSpec cam;
    cam.axis_view = "+z";
    const RenderParams p = make_render_params(make_camera(cam, vol.extent), s, vol, tfd);
    ASSERT_TRUE(p.flags & flag_no_data);
    GpuRenderer r(ctx(), vol);
    r.set_transfer_function(tfd);
    const RgbaImage gpu = r.render(p), cpu = render_reference(vol, tfd, p);
    EXPECT_TRUE(test::images_match("raycast_no_data", gpu.width, gpu.height, gpu.to_rgba8(), cpu.to_rgba8(), reference_tolerance()));
    // One half of the image (which one depends on the view's right vector) shows nothing.
    double left = 0, right = 0;
    for (std::uint32_t y = 0; y < gpu.height; ++y)
        for (std::uint32_t x = 0; x < gpu.width; ++x) {
            const float red = gpu.rgba[4 * (x + std::size_t{gpu.width} * y)];
            (x < gpu.width / 2 ? left : right) += red;
        }
    EXPECT_LT(std::min(left, right), 1e-3) << "samples without data were drawn";
    EXPECT_GT(std::max(left, right), 100.0);
}

TEST_F(GpuTest, VisibilityLeavesVoxelsWithoutDataOutOfEveryBin) {
    const VolumeRenderData vol = prepare_volume(test::masked_sphere({30, 28, 26}));
    ASSERT_GT(vol.no_data_voxels, 0u);
    VisibilityParams vp;
    vp.image = 40;
    vp.intensity_bins = 64;
    vp.gradient_bins = 8;
    const auto alpha = corrected_opacity(test::random_opacity(64 * 8, 4, false), vp.step);
    vp.replay = false;
    GpuVisibility march(ctx(), vol, vp);
    vp.replay = true;
    GpuVisibility replay(ctx(), vol, vp);
    const VisibilityBins m = march.compute(alpha), c = visibility_reference(vol, alpha, march.views());
    replay.compute(alpha);                                // records the runs
    const VisibilityBins rp = replay.compute(alpha);      // replays them
    EXPECT_GT(replay.recorded_runs(), 0u);
    const double tol = exact_driver() ? 0.0 : 1e-4;
    double total = 0;
    for (std::size_t b = 0; b < c.e.size(); ++b) {
        EXPECT_NEAR(m.e[b], c.e[b], tol * (1 + c.e[b])) << "bin " << b;
        EXPECT_EQ(rp.e[b], m.e[b]) << "bin " << b;
        total += c.e[b];
    }
    // The sphere alone: far fewer samples than the whole box would give.
    VolumeRenderData filled = vol;
    filled.no_data.clear();
    const VisibilityBins all = visibility_reference(filled, alpha, visibility_params(filled, vp));
    double all_total = 0;
    for (const double e : all.e) all_total += e;
    EXPECT_LT(total, 0.7 * all_total);
    EXPECT_GT(total, 0.0);
}

TEST_F(GpuTest, IgmHistogramOnTheDeviceSkipsVoxelsWithoutData) {
    const Volume v = test::masked_sphere({33, 30, 27});
    const VolumeRenderData vol = prepare_volume(v);
    const IgmHistogram gpu = igm_histogram_gpu(ctx(), vol, 128, 16), cpu = igm_histogram_reference(vol, 128, 16);
    double total = 0;
    for (std::size_t b = 0; b < cpu.counts.size(); ++b) {
        ASSERT_EQ(gpu.counts[b], cpu.counts[b]) << "bin " << b;
        total += gpu.counts[b];
    }
    EXPECT_EQ(total, static_cast<double>(v.voxel_count() - vol.no_data_voxels));
}
