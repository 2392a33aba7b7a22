// shaders/raycast.comp against the C++ reference renderer on phantoms and real data, plus
// empty-space skipping invariance and the label / multiplier hooks.
#include <cmath>

#include "engine/io/volume_reader.hpp"
#include "engine/render/device_volume.hpp"
#include "engine/render/exposure.hpp"
#include "engine/render/gpu_renderer.hpp"
#include "engine/render/reference_renderer.hpp"
#include "engine/tf/presets.hpp"
#include "tests/support/gpu_env.hpp"
#include "tests/support/image_compare.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/phantoms.hpp"

using namespace vistf;
using vistf::test::GpuTest;

namespace {

RenderSettings small_settings() {
    RenderSettings s;
    s.width = 128;
    s.height = 112;  // not square, not a multiple of the workgroup
    return s;
}

// A 2-D TF: opacity grows with gradient magnitude (boundaries), colour with intensity.
TransferFunction boundary_tf_2d() {
    TransferFunction tf;
    tf.intensity_bins = 64;
    tf.gradient_bins = 16;
    for (std::uint32_t g = 0; g < 16; ++g)
        for (std::uint32_t i = 0; i < 64; ++i) {
            const float x = (i + 0.5f) / 64, y = (g + 0.5f) / 16;
            tf.rgba.push_back({x, 0.5f + 0.5f * y, 1 - x, i < 8 ? 0.0f : 0.6f * y});
        }
    return tf;
}

void expect_gpu_equals_reference(const gpu::Context& ctx, const std::string& name, const Volume& v, const TransferFunction& tf,
                                 const RenderSettings& s, const CameraSpec& cam) {
    const VolumeRenderData vol = prepare_volume(v, tf.gradient_max);
    const TfRenderData tfd = prepare_tf(tf, vol, s.step);
    const RenderParams p = make_render_params(make_camera(cam, vol.extent), s, vol, tfd);
    GpuRenderer r(ctx, vol);
    r.set_transfer_function(tfd);
    const RgbaImage gpu = r.render(p);
    const RgbaImage cpu = render_reference(vol, tfd, p);
    EXPECT_TRUE(test::images_match(name, gpu.width, gpu.height, gpu.to_rgba8(), cpu.to_rgba8(), test::reference_image_tolerance(ctx)));
    // Not a blank image: something was rendered.
    double alpha = 0;
    for (std::size_t i = 3; i < cpu.rgba.size(); i += 4) alpha += cpu.rgba[i];
    EXPECT_GT(alpha, 0.0) << name << " is empty";
}

struct Case {
    const char* name;
    Volume (*volume)();
    bool two_d, shading, ortho, jitter;
};

}  // namespace

TEST_F(GpuTest, RaycastMatchesReferenceOnPhantoms) {
    const Case cases[] = {
        {"sphere_1d", &test::sphere_phantom, false, false, false, true},
        {"sphere_2d_shaded", &test::sphere_phantom, true, true, false, true},
        {"shells_aniso_shaded", &test::shells_phantom, false, true, true, false},
        {"shells_2d", &test::shells_phantom, true, false, false, true},
        {"ramp_ortho", &test::ramp_phantom, false, false, true, true},
        {"checkerboard_shaded", &test::checkerboard_phantom, false, true, false, true},
    };
    const TransferFunction soft = *find_preset("ct-soft-tissue");
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        RenderSettings s = small_settings();
        s.shading = c.shading;
        s.jitter = c.jitter;
        CameraSpec cam;
        cam.orthographic = c.ortho;
        cam.azimuth_deg = 35;
        cam.elevation_deg = 25;
        expect_gpu_equals_reference(ctx(), std::string("raycast_") + c.name, c.volume(), c.two_d ? boundary_tf_2d() : soft, s, cam);
    }
}

TEST_F(GpuTest, RaycastMatchesReferenceOnRealData) {
    const std::pair<const char*, const char*> cases[] = {
        {"ct/tooth.nrrd", "ct-bone"}, {"ct/headsq/quarter.nhdr", "ct-soft-tissue"}, {"sim/hydrogen.vti", "mr-brain"}, {"mr/pyradiomics/brain1_image.nrrd", "mr-brain"}};
    for (const auto& [file, preset] : cases) {
        const auto path = test::shared_data(file);
        VISTF_REQUIRE_SHARED(path);
        SCOPED_TRACE(file);
        std::string name = std::string("raycast_real_") + file;
        for (char& ch : name) if (ch == '/' || ch == '.') ch = '_';
        expect_gpu_equals_reference(ctx(), name, io::read_volume(path), *find_preset(preset), small_settings(), CameraSpec{});
    }
}

TEST_F(GpuTest, EmptySpaceSkippingDoesNotChangeTheImage) {
    const Volume v = test::shells_phantom();
    const TransferFunction tf = *find_preset("ct-bone");
    const VolumeRenderData vol = prepare_volume(v);
    const TfRenderData tfd = prepare_tf(tf, vol, RenderSettings{}.step);
    std::size_t empty = 0;
    for (auto o : tfd.occupancy) empty += o == 0;
    ASSERT_GT(empty, tfd.occupancy.size() / 4) << "the phantom should have transparent blocks to skip";
    RenderSettings with = small_settings(), without = small_settings();
    without.skipping = false;
    const Camera cam = make_camera(CameraSpec{}, vol.extent);
    GpuRenderer r(ctx(), vol);
    r.set_transfer_function(tfd);
    const RgbaImage a = r.render(make_render_params(cam, with, vol, tfd));
    const RgbaImage b = r.render(make_render_params(cam, without, vol, tfd));
    ASSERT_EQ(a.rgba.size(), b.rgba.size());
    float worst = 0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i) worst = std::max(worst, std::fabs(a.rgba[i] - b.rgba[i]));
    EXPECT_EQ(worst, 0.0f) << "skipping changed the image (max difference " << worst << ")";
}

TEST_F(GpuTest, PairedAndPlainTexelsGiveTheSameImage) {
    // x-paired images (4 fetches per sample) and plain ones (8): the same values, so the same
    // image bit for bit, with the 2-D TF and shading (gradient fetches) and without.
    const VolumeRenderData vol = prepare_volume(test::shells_phantom());
    GpuRenderer paired(ctx(), vol), plain(ctx(), vol, /*x_pairs=*/false);
    ASSERT_TRUE(paired.x_paired());
    ASSERT_FALSE(plain.x_paired());
    for (const char* preset : {"ct-bone", "ct-soft-tissue"}) {
        const TfRenderData tfd = prepare_tf(*find_preset(preset), vol, RenderSettings{}.step);
        RenderSettings s = small_settings();
        s.shading = std::string(preset) == "ct-soft-tissue";
        const RenderParams p = make_render_params(make_camera(CameraSpec{}, vol.extent), s, vol, tfd);
        paired.set_transfer_function(tfd);
        plain.set_transfer_function(tfd);
        EXPECT_EQ(paired.render(p).rgba, plain.render(p).rgba) << preset;
    }
}

TEST_F(GpuTest, PairedImagesGiveWayUnderTheAllocationLimit) {
    // A device whose maxMemoryAllocationSize cannot hold the x-paired gradient image (RGBA16
    // per pair) renders with plain images instead, and the image is the same.
    const VolumeRenderData vol = prepare_volume(test::shells_phantom());
    const std::uint64_t paired_gradient = 8ull * (vol.dims[0] + 1) * vol.dims[1] * vol.dims[2];
    gpu::ContextOptions o;
    o.validation = true;
    o.max_allocation_bytes = paired_gradient - 1;
    const gpu::Context capped(o);
    const DeviceVolume on_capped(capped, vol), on_full(ctx(), vol);
    EXPECT_FALSE(on_capped.x_pairs_fit());
    EXPECT_TRUE(on_full.x_pairs_fit());
    GpuRenderer plain(on_capped), paired(on_full);
    EXPECT_FALSE(plain.x_paired());
    EXPECT_TRUE(paired.x_paired());
    const TfRenderData tfd = prepare_tf(*find_preset("ct-bone"), vol, RenderSettings{}.step);
    const RenderParams p = make_render_params(make_camera(CameraSpec{}, vol.extent), small_settings(), vol, tfd);
    plain.set_transfer_function(tfd);
    paired.set_transfer_function(tfd);
    EXPECT_EQ(plain.render(p).rgba, paired.render(p).rgba);
    for (const auto& m : capped.validation_messages()) ADD_FAILURE() << "validation message: " << m;
}

TEST_F(GpuTest, ExposureAtGainOneComposesAsTheRayCaster) {
    // The front ends render over transparency and let expose() lay the background: at gain 1
    // that must be the picture the ray caster composites over the background itself.
    const VolumeRenderData vol = prepare_volume(test::shells_phantom());
    const TfRenderData tfd = prepare_tf(*find_preset("ct-soft-tissue"), vol, RenderSettings{}.step);
    RenderSettings s = small_settings();
    s.background = {0.2f, 0.3f, 0.4f, 1.0f};
    GpuRenderer r(ctx(), vol);
    r.set_transfer_function(tfd);
    const Camera cam = make_camera(CameraSpec{}, vol.extent);
    const RgbaImage direct = r.render(make_render_params(cam, s, vol, tfd));
    std::vector<RgbaImage> exposed{r.render(make_render_params(cam, for_exposure(s), vol, tfd))};
    expose(exposed, 1.0, s.background);
    EXPECT_TRUE(test::images_match("exposure_gain_one", direct.width, direct.height, exposed[0].to_rgba8(), direct.to_rgba8(), reference_tolerance()));
}

TEST_F(GpuTest, LabelHookHidesAndRecoloursLabels) {
    const Volume v = test::sphere_phantom();
    VolumeRenderData vol = prepare_volume(v);
    LabelHook labels;
    labels.ids.resize(v.voxel_count());
    for (std::size_t z = 0; z < v.dims[2]; ++z)
        for (std::size_t y = 0; y < v.dims[1]; ++y)
            for (std::size_t x = 0; x < v.dims[0]; ++x) labels.ids[v.index(x, y, z)] = x < v.dims[0] / 2 ? 1 : 2;
    labels.rgba = {{0, 0, 0, 0}, {1, 0, 0, 0.3f}, {0, 0, 1, 0.0f}};  // label 2 hidden
    vol.labels = labels;
    const TfRenderData tfd = prepare_tf(*find_preset("ct-bone"), vol, small_settings().step);
    RenderSettings s = small_settings();
    s.shading = false;
    CameraSpec cam;
    cam.axis_view = "+z";  // screen x follows +x: the left half holds label 1
    const RenderParams p = make_render_params(make_camera(cam, vol.extent), s, vol, tfd);
    GpuRenderer r(ctx(), vol);
    r.set_transfer_function(tfd);
    const RgbaImage gpu = r.render(p);
    const RgbaImage cpu = render_reference(vol, tfd, p);
    EXPECT_TRUE(test::images_match("raycast_labels", gpu.width, gpu.height, gpu.to_rgba8(), cpu.to_rgba8(), reference_tolerance()));
    double left = 0, right = 0, blue = 0;
    for (std::uint32_t y = 0; y < gpu.height; ++y)
        for (std::uint32_t x = 0; x < gpu.width; ++x) {
            const float* px = &gpu.rgba[4 * (x + std::size_t{gpu.width} * y)];
            (x < gpu.width / 2 ? left : right) += px[0];
            blue += px[2];
        }
    EXPECT_GT(left, 10.0);
    EXPECT_LT(right, 1.0) << "the hidden label is visible";
    EXPECT_LT(blue, 1e-3);
}

TEST_F(GpuTest, OpacityMultiplierHookScalesOpacity) {
    const Volume v = test::sphere_phantom();
    VolumeRenderData vol = prepare_volume(v);
    std::vector<float> m(v.voxel_count());
    for (std::size_t z = 0; z < v.dims[2]; ++z)
        for (std::size_t y = 0; y < v.dims[1]; ++y)
            for (std::size_t x = 0; x < v.dims[0]; ++x) m[v.index(x, y, z)] = y < v.dims[1] / 2 ? 0.0f : 3.0f;
    vol.opacity_multiplier = m;
    const TfRenderData tfd = prepare_tf(*find_preset("ct-soft-tissue"), vol, small_settings().step);
    RenderSettings s = small_settings();
    CameraSpec cam;
    cam.axis_view = "+x";
    const RenderParams p = make_render_params(make_camera(cam, vol.extent), s, vol, tfd);
    GpuRenderer r(ctx(), vol);
    r.set_transfer_function(tfd);
    const RgbaImage gpu = r.render(p);
    const RgbaImage cpu = render_reference(vol, tfd, p);
    EXPECT_TRUE(test::images_match("raycast_multiplier", gpu.width, gpu.height, gpu.to_rgba8(), cpu.to_rgba8(), reference_tolerance()));
}

// Hooks given beside the volume (RenderHooks, as the viewer does so that a job can share the
// volume) render exactly what the same hooks inside VolumeRenderData render; a hook of the
// wrong size is refused, naming it.
TEST_F(GpuTest, HooksBesideTheVolumeRenderAsHooksInIt) {
    const Volume v = test::sphere_phantom();
    const VolumeRenderData plain = prepare_volume(v);
    LabelHook labels;
    labels.ids.resize(v.voxel_count());
    std::vector<float> m(v.voxel_count());
    for (std::size_t z = 0; z < v.dims[2]; ++z)
        for (std::size_t y = 0; y < v.dims[1]; ++y)
            for (std::size_t x = 0; x < v.dims[0]; ++x) {
                labels.ids[v.index(x, y, z)] = x < v.dims[0] / 2 ? 1 : 2;
                m[v.index(x, y, z)] = y < v.dims[1] / 2 ? 0.5f : 2.0f;
            }
    labels.rgba = {{0, 0, 0, 0}, {1, 0, 0, 0.3f}, {0, 1, 0, 0.6f}};
    labels.replace = false;  // modulate: the TF and both hooks all show
    VolumeRenderData with = plain;
    with.labels = labels;
    with.opacity_multiplier = m;
    const TfRenderData tfd = prepare_tf(*find_preset("ct-bone"), plain, small_settings().step);
    const RenderSettings s = small_settings();
    const Camera cam = make_camera(CameraSpec{}, plain.extent);
    GpuRenderer inside(ctx(), with);
    inside.set_transfer_function(tfd);
    const RgbaImage a = inside.render(make_render_params(cam, s, with, tfd));
    const DeviceVolume device(ctx(), plain);
    const RenderHooks hooks{&labels, &m};
    GpuRenderer beside(device, hooks);
    beside.set_transfer_function(tfd);
    const RgbaImage b = beside.render(make_render_params(cam, s, plain, tfd, hooks));
    EXPECT_EQ(make_render_params(cam, s, plain, tfd, hooks).flags, make_render_params(cam, s, with, tfd).flags);
    EXPECT_EQ(a.rgba, b.rgba);
    GpuRenderer none(device);
    none.set_transfer_function(tfd);
    EXPECT_NE(none.render(make_render_params(cam, s, plain, tfd)).rgba, b.rgba) << "the hooks change the picture";
    std::vector<float> short_m(m.begin(), m.end() - 1);
    try {
        GpuRenderer bad(device, RenderHooks{nullptr, &short_m});
        ADD_FAILURE() << "a multiplier of the wrong size was taken";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("opacity multiplier"), std::string::npos) << e.what();
    }
}

TEST_F(GpuTest, NewTfAndImageSizesKeepThePipelines) {
    // A viewer changes the TF resolution and the window size all the time: descriptor sets are
    // made anew from an arena, the compiled pipelines stay, and the images stay right.
    const VolumeRenderData vol = prepare_volume(test::shells_phantom());
    GpuRenderer r(ctx(), vol);
    TransferFunction small = boundary_tf_2d(), large = boundary_tf_2d();
    large.intensity_bins = 128;
    large.rgba.clear();
    for (std::uint32_t g = 0; g < 16; ++g)
        for (std::uint32_t i = 0; i < 128; ++i) large.rgba.push_back({0.5f, (i + 0.5f) / 128, 0.2f, i < 16 ? 0.0f : 0.4f * (g + 1) / 16});
    int built = -1;
    for (int round = 0; round < 2; ++round)
        for (const TransferFunction* tf : {&small, &large}) {
            for (const std::uint32_t side : {48u, 40u, 64u}) {
                const TfRenderData tfd = prepare_tf(*tf, vol, RenderSettings{}.step);
                RenderSettings s;
                s.width = s.height = side;
                const RenderParams p = make_render_params(make_camera(CameraSpec{}, vol.extent), s, vol, tfd);
                r.set_transfer_function(tfd);
                const RgbaImage gpu = r.render(p);
                EXPECT_TRUE(test::images_match("resized", gpu.width, gpu.height, gpu.to_rgba8(), render_reference(vol, tfd, p).to_rgba8(), reference_tolerance()));
                if (built < 0) built = r.pipelines_built();
                EXPECT_EQ(r.pipelines_built(), built) << "a pipeline was compiled again";
            }
        }
    EXPECT_EQ(built, 1);
}
