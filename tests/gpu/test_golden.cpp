// Golden images of real data with presets (assets/golden/cases.json), rendered on the GPU.
// Set VISTF_UPDATE_GOLDEN=1 to rewrite them (and look at them before committing).
#include <fstream>

#include <nlohmann/json.hpp>

#include "engine/io/volume_reader.hpp"
#include "engine/render/gpu_renderer.hpp"
#include "engine/tf/presets.hpp"
#include "tests/support/gpu_env.hpp"
#include "tests/support/image_compare.hpp"
#include "tests/support/paths.hpp"

using namespace vistf;
using vistf::test::GpuTest;

TEST_F(GpuTest, GoldenImagesOfRealData) {
    const auto golden_dir = test::source_dir() / "assets" / "golden";
    std::ifstream f(golden_dir / "cases.json");
    ASSERT_TRUE(f) << "missing assets/golden/cases.json";
    const auto cases = nlohmann::json::parse(f);
    const bool update = std::getenv("VISTF_UPDATE_GOLDEN") && std::string(std::getenv("VISTF_UPDATE_GOLDEN")) == "1";
    int compared = 0;
    for (const auto& c : cases) {
        const std::string name = c["name"];
        const auto path = test::shared_data(c["file"].get<std::string>());
        if (!std::filesystem::exists(path)) {
            std::printf("golden %s skipped: %s is not present\n", name.c_str(), path.c_str());
            continue;
        }
        SCOPED_TRACE(name);
        const Volume volume = io::read_volume(path);
        const TransferFunction tf = *fit_preset(c["tf"].get<std::string>(), volume);  // as render fits it
        const VolumeRenderData vol = prepare_volume(volume, tf.gradient_max);
        RenderSettings s;
        const TfRenderData tfd = prepare_tf(tf, vol, s.step);
        s.width = c["size"][0];
        s.height = c["size"][1];
        CameraSpec cam;
        cam.azimuth_deg = c["azimuth"];
        cam.elevation_deg = c["elevation"];
        GpuRenderer r(ctx(), vol);
        r.set_transfer_function(tfd);
        const RgbaImage img = r.render(make_render_params(make_camera(cam, vol.extent), s, vol, tfd));
        const auto png = golden_dir / (name + ".png");
        if (update) {
            write_png(png, img);
            std::printf("golden %s rewritten\n", png.c_str());
            continue;
        }
        std::uint32_t w = 0, h = 0;
        const auto expected = read_png_rgba(png, w, h);
        ASSERT_EQ(w, img.width);
        ASSERT_EQ(h, img.height);
        test::ImageTolerance tol;
        tol.max_diff = c.value("max_diff", 2);
        tol.allowed_fraction = c.value("allowed_fraction", 0.001);
        EXPECT_TRUE(test::images_match("golden_" + name, w, h, img.to_rgba8(), expected, tol));
        ++compared;
    }
    if (!update && compared == 0 && test::shared_data_required()) FAIL() << "no golden case has its data, and CI provides ../shared";
    if (!update && compared == 0) GTEST_SKIP() << "skipped: no golden case has its data in ../shared/data";
}
