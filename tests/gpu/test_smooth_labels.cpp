// Smooth label boundaries (issue 35): a label hook picks each sample's label by the membership
// of its 8 neighbouring voxels (smooth_label), so that a labelled sphere's silhouette follows
// the sphere instead of the voxel grid's steps, and labels are exact away from the boundary.
#include <cmath>

#include "engine/render/gpu_renderer.hpp"
#include "engine/render/reference_renderer.hpp"
#include "tests/support/gpu_env.hpp"
#include "tests/support/image_compare.hpp"
#include "tests/support/phantoms.hpp"

using namespace vistf;
using vistf::test::GpuTest;

namespace {

constexpr std::size_t kGrid = 32;
constexpr std::uint32_t kPixels = 512;  // about 9.2 pixels per voxel (the view fits the grid's bounding sphere)

// Two spheres of radius 7.3 voxels side by side along x: ids 1 (red) and 2 (green).
VolumeRenderData two_spheres(bool smooth) {
    const Volume v = test::make_phantom({kGrid, kGrid, kGrid}, ScalarType::u8, [](double, double, double) { return 100; });
    VolumeRenderData vol = prepare_volume(v);
    LabelHook labels;
    labels.smooth = smooth;
    labels.ids.resize(v.voxel_count());
    for (std::size_t z = 0; z < kGrid; ++z)
        for (std::size_t y = 0; y < kGrid; ++y)
            for (std::size_t x = 0; x < kGrid; ++x) {
                auto inside = [&](double cx) { return std::hypot(x - cx, y - 15.5, z - 15.5) < 7.3; };
                labels.ids[v.index(x, y, z)] = inside(8.0) ? 1 : inside(23.0) ? 2 : 0;
            }
    labels.rgba = {{0, 0, 0, 0}, {1, 0, 0, 1}, {0, 1, 0, 1}};
    vol.labels = labels;
    return vol;
}

RenderParams top_view(const VolumeRenderData& vol, const TfRenderData& tfd) {
    RenderSettings s;
    s.width = s.height = kPixels;
    s.shading = false;
    s.jitter = false;
    s.background = {0, 0, 0, 0};  // alpha is then the spheres' coverage
    CameraSpec cam;
    cam.axis_view = "+z";
    cam.orthographic = true;
    return make_render_params(make_camera(cam, vol.extent), s, vol, tfd);
}

TfRenderData no_tf(const VolumeRenderData& vol) {
    TransferFunction none;
    none.intensity_bins = 1;
    none.rgba.assign(1, {0, 0, 0, 0});
    return prepare_tf(none, vol, 0.5);
}

// The left edge of the red sphere's silhouette per image row, over the rows where the edge is
// steep enough to be measured by rows; then how rough it is: the RMS of its second
// differences (a staircase jumps by a voxel's pixels, a circle bends by a pixel or so).
double edge_roughness(const RgbaImage& image) {
    std::vector<double> edge;
    for (std::uint32_t y = kPixels / 2 - 40; y < kPixels / 2 + 40; ++y) {  // the middle 60% of the sphere's rows
        for (std::uint32_t x = 0; x < kPixels / 2; ++x)
            if (image.rgba[4 * (x + std::size_t{kPixels} * y) + 3] > 0.5f) {
                edge.push_back(x);
                break;
            }
    }
    double sum = 0;
    for (std::size_t i = 1; i + 1 < edge.size(); ++i) sum += std::pow(edge[i + 1] - 2 * edge[i] + edge[i - 1], 2);
    return std::sqrt(sum / static_cast<double>(edge.size() - 2));
}

}  // namespace

TEST_F(GpuTest, SmoothLabelsEqualTheReference) {
    for (const bool smooth : {true, false}) {
        const VolumeRenderData vol = two_spheres(smooth);
        const TfRenderData tfd = no_tf(vol);
        const RenderParams p = top_view(vol, tfd);
        GpuRenderer r(ctx(), vol);
        r.set_transfer_function(tfd);
        const RgbaImage gpu = r.render(p), cpu = render_reference(vol, tfd, p);
        EXPECT_TRUE(test::images_match(smooth ? "labels_smooth" : "labels_nearest", gpu.width, gpu.height, gpu.to_rgba8(), cpu.to_rgba8(), reference_tolerance()));
    }
}

TEST_F(GpuTest, SmoothLabelsFollowTheSphereAndAreExactInside) {
    RgbaImage image[2];
    for (const bool smooth : {false, true}) {
        const VolumeRenderData vol = two_spheres(smooth);
        const TfRenderData tfd = no_tf(vol);
        GpuRenderer r(ctx(), vol);
        r.set_transfer_function(tfd);
        image[smooth] = r.render(top_view(vol, tfd));
    }
    const double nearest = edge_roughness(image[0]), smooth = edge_roughness(image[1]);
    EXPECT_GT(nearest, 2.0) << "the nearest voxel's label should show the grid's steps";
    EXPECT_LT(smooth, 1.0) << "the smooth boundary should follow the sphere to within about a pixel per row";
    EXPECT_LT(smooth, 0.35 * nearest);
    std::printf("edge roughness (RMS second difference, pixels): nearest %.2f, smooth %.2f\n", nearest, smooth);
    // Away from the boundary (the spheres' centre cells), both give the label's colour exactly.
    for (const int k : {0, 1}) {
        for (const auto& [cx, channel] : {std::pair{8.0, 0}, std::pair{23.0, 1}}) {
            const auto px = static_cast<std::size_t>(kPixels / 2 + (cx - 15.5) * 9.2);
            const std::size_t py = kPixels / 2;
            const float* c = &image[k].rgba[4 * (px + kPixels * py)];
            EXPECT_FLOAT_EQ(c[channel], 1.0f) << (k ? "smooth" : "nearest") << " at x " << cx;
            EXPECT_FLOAT_EQ(c[1 - channel], 0.0f) << (k ? "smooth" : "nearest") << " at x " << cx;
        }
    }
}
