// Analytic checks of the ray caster: Beer-Lambert transmittance through a homogeneous slab
// (independent of the step, thanks to opacity correction) and where a single bright voxel
// appears on screen.
#include <cmath>

#include "engine/render/gpu_renderer.hpp"
#include "engine/render/reference_renderer.hpp"
#include "tests/support/gpu_env.hpp"
#include "tests/support/phantoms.hpp"

using namespace vistf;
using vistf::test::GpuTest;

namespace {

TransferFunction constant_tf(float alpha) {
    TransferFunction tf;
    tf.intensity_bins = 4;
    tf.rgba.assign(4, {1, 1, 1, alpha});
    return tf;
}

}  // namespace

TEST_F(GpuTest, SlabTransmittanceFollowsBeerLambertForEveryStep) {
    // 16 x 16 x 64 voxels of 1 mm, looked through along z: 64 mm of material whose TF
    // opacity is 0.02 per reference length (1 mm): T = 0.98^64.
    const Volume v = test::make_phantom({16, 16, 64}, ScalarType::u8, [](double, double, double) { return 100; });
    const float alpha = 0.02f;
    const double expected = std::pow(1.0 - alpha, 64.0);
    const VolumeRenderData vol = prepare_volume(v);
    GpuRenderer r(ctx(), vol);
    CameraSpec cam;
    cam.axis_view = "+z";
    cam.orthographic = true;
    for (double step : {0.25, 0.5, 1.0, 2.0}) {
        RenderSettings s;
        s.width = s.height = 33;
        s.step = step;
        s.shading = false;
        s.jitter = false;
        s.background = {0, 0, 0, 0};
        const TfRenderData tfd = prepare_tf(constant_tf(alpha), vol, step);
        r.set_transfer_function(tfd);
        const RenderParams p = make_render_params(make_camera(cam, vol.extent), s, vol, tfd);
        const std::size_t centre = 4 * (16 + 33 * 16);
        for (const RgbaImage& img : {r.render(p), render_reference(vol, tfd, p)}) {
            const double transmittance = 1.0 - img.rgba[centre + 3];
            // Samples run from the entry to the exit inclusive: one extra sample's worth at most.
            EXPECT_NEAR(transmittance, expected, expected * (1 - std::pow(1 - alpha, step)) + 1e-4) << "step " << step;
        }
    }
}

TEST_F(GpuTest, SingleBrightVoxelAppearsWhereTheCameraProjectsIt) {
    const std::array<std::size_t, 3> d{33, 33, 33};
    const std::array<std::size_t, 3> hot{24, 10, 16};
    const Volume v = test::make_phantom(d, ScalarType::u8, [&](double x, double y, double z) {
        return (x == hot[0] && y == hot[1] && z == hot[2]) ? 255 : 0;
    });
    TransferFunction tf;
    tf.intensity_bins = 256;
    for (int i = 0; i < 256; ++i) tf.rgba.push_back({1, 1, 1, i >= 128 ? 1.0f : 0.0f});
    const VolumeRenderData vol = prepare_volume(v);
    const TfRenderData tfd = prepare_tf(tf, vol, 0.1);
    GpuRenderer r(ctx(), vol);
    r.set_transfer_function(tfd);
    // The voxel's centre in the physical frame (box centred at the origin).
    const Vec3 point{(hot[0] + 0.5) - d[0] / 2.0, (hot[1] + 0.5) - d[1] / 2.0, (hot[2] + 0.5) - d[2] / 2.0};
    for (bool ortho : {true, false}) {
        CameraSpec spec;
        spec.orthographic = ortho;
        spec.azimuth_deg = 40;
        spec.elevation_deg = 15;
        const Camera cam = make_camera(spec, vol.extent);
        RenderSettings s;
        s.width = s.height = 200;
        s.shading = false;
        s.step = 0.1;
        s.background = {0, 0, 0, 0};  // alpha then measures the voxel alone
        const RgbaImage img = r.render(make_render_params(cam, s, vol, tfd));
        double sx = 0, sy = 0, n = 0;
        for (std::uint32_t y = 0; y < s.height; ++y)
            for (std::uint32_t x = 0; x < s.width; ++x) {
                const float a = img.rgba[4 * (x + std::size_t{s.width} * y) + 3];
                sx += a * (x + 0.5);
                sy += a * (y + 0.5);
                n += a;
            }
        ASSERT_GT(n, 0.0) << "the voxel is not visible";
        // Project independently: offset from the eye in the camera basis.
        const Vec3 rel{point[0] - cam.eye[0], point[1] - cam.eye[1], point[2] - cam.eye[2]};
        auto dot = [](const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
        double u = dot(rel, cam.right), w = dot(rel, cam.up);
        if (ortho) { u /= cam.half_extent; w /= cam.half_extent; }
        else { const double depth = dot(rel, cam.forward); u /= depth * cam.half_extent; w /= depth * cam.half_extent; }
        const double px = (u + 1) / 2 * s.width, py = (1 - w) / 2 * s.height;
        EXPECT_NEAR(sx / n, px, 1.5) << (ortho ? "orthographic" : "perspective");
        EXPECT_NEAR(sy / n, py, 1.5) << (ortho ? "orthographic" : "perspective");
    }
}

TEST_F(GpuTest, OpacityMultiplierScalesASlabsOpacityAnalytically) {
    // The slab above at step 1, with a per-voxel multiplier m on the sample opacity:
    // T = (1 - m a)^64. m = 0.5 lets about twice as much light through as m = 1; m = 0 all.
    const Volume v = test::make_phantom({16, 16, 64}, ScalarType::u8, [](double, double, double) { return 100; });
    const float alpha = 0.02f;
    CameraSpec cam;
    cam.axis_view = "+z";
    cam.orthographic = true;
    RenderSettings s;
    s.width = s.height = 33;
    s.step = 1.0;
    s.shading = false;
    s.jitter = false;
    s.background = {0, 0, 0, 0};
    const std::size_t centre = 4 * (16 + 33 * 16);
    for (const float m : {1.0f, 0.5f, 0.0f}) {
        VolumeRenderData vol = prepare_volume(v);
        vol.opacity_multiplier = std::vector<float>(v.voxel_count(), m);
        GpuRenderer r(ctx(), vol);
        const TfRenderData tfd = prepare_tf(constant_tf(alpha), vol, s.step);
        r.set_transfer_function(tfd);
        const RenderParams p = make_render_params(make_camera(cam, vol.extent), s, vol, tfd);
        const double expected = std::pow(1.0 - m * alpha, 64.0);
        for (const RgbaImage& img : {r.render(p), render_reference(vol, tfd, p)}) {
            const double transmittance = 1.0 - img.rgba[centre + 3];
            EXPECT_NEAR(transmittance, expected, expected * m * alpha + 1e-4) << "multiplier " << m;
        }
    }
}
