// A float volume with NaN outside the data, as FSL and SPM write a masked brain: `info`
// counts the voxels without data, `igm-histogram` leaves them out, `render` draws them
// transparent and `auto-tf` designs a TF from the rest.
#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/io/map_io.hpp"
#include "engine/io/nifti_writer.hpp"
#include "engine/render/image_io.hpp"
#include "engine/volume/no_data.hpp"
#include "tests/support/gpu_env.hpp"
#include "tests/support/no_data_phantom.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/run_cli.hpp"

using namespace vistf;
using test::run_vistf;

namespace {

using test::q;

}  // namespace

TEST(CliNoData, EveryCommandWorksOnAVolumeWithNan) {
    const auto dir = test::scratch_dir();
    const Volume v = test::masked_sphere({40, 36, 32});
    const std::size_t holes = count_no_data(v);
    io::write_nifti(dir / "masked.nii", v);

    const auto info = run_vistf("info " + q(dir / "masked.nii") + " --report " + q(dir / "info.json"));
    ASSERT_EQ(info.code, 0) << info.err;
    EXPECT_NE(info.out.find("no data"), std::string::npos) << info.out;
    EXPECT_NE(info.err.find("treated as no data"), std::string::npos) << info.err;
    const auto ji = nlohmann::json::parse(test::slurp(dir / "info.json"));
    EXPECT_EQ(ji["nonfinite_voxels"], holes);
    EXPECT_TRUE(std::isfinite(ji["range"][0].get<double>()) && std::isfinite(ji["range"][1].get<double>()));
    EXPECT_GT(ji["range"][0].get<double>(), 400.0) << "the range is that of the data";

    const auto h = run_vistf("--quiet igm-histogram " + q(dir / "masked.nii") + " --bins 64x8 -o " + q(dir / "h.npy"));
    ASSERT_EQ(h.code, 0) << h.err;
    double counted = 0;
    for (const float c : io::read_map(dir / "h.npy").values) counted += std::expm1(c);
    EXPECT_NEAR(counted, static_cast<double>(v.voxel_count() - holes), 1e-4 * static_cast<double>(v.voxel_count()));  // float log1p round trips

    const auto r = run_vistf("--quiet render " + q(dir / "masked.nii") + " --tf ct-soft-tissue --size 64x64 -o " + q(dir / "r.png"));
    if (r.code == 4 && !test::in_ci()) GTEST_SKIP() << "skipped: no usable Vulkan device: " << r.err;
    ASSERT_EQ(r.code, 0) << r.err;
    std::uint32_t w = 0, hh = 0;
    const auto px = read_png_rgba(dir / "r.png", w, hh);
    EXPECT_EQ(px[0] + px[1] + px[2], 0) << "a corner (only voxels without data) is background";

    const auto a = run_vistf("--quiet auto-tf " + q(dir / "masked.nii") + " --iterations 3 -o " + q(dir / "tf.json") + " --report " + q(dir / "a.json") +
                             " --render " + q(dir / "view.png"));
    ASSERT_EQ(a.code, 0) << a.err;
    const auto ja = nlohmann::json::parse(test::slurp(dir / "a.json"));
    ASSERT_FALSE(ja["js_divergence"].empty());
    for (const auto& d : ja["js_divergence"]) EXPECT_TRUE(d.is_number() && std::isfinite(d.get<double>())) << ja["js_divergence"];
    EXPECT_LT(ja["js_divergence"].back().get<double>(), ja["js_divergence"].front().get<double>());
    EXPECT_TRUE(std::filesystem::exists(dir / "view.png"));
}
