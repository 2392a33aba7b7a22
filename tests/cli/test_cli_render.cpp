// `vistf render`: outputs, report, and bad input (TF shape, values, view, size) exiting 2
// without writing anything.
#include <fstream>

#include <regex>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/render/image_io.hpp"
#include "tests/support/gpu_env.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/run_cli.hpp"

using namespace vistf;
using test::run_vistf;

namespace {

using test::q;

std::filesystem::path write_tf(const std::filesystem::path& dir, const std::string& name, const nlohmann::json& j) {
    const auto p = dir / name;
    std::ofstream(p) << j.dump();
    return p;
}

nlohmann::json one_d_tf(std::size_t entries, double value) {
    nlohmann::json rgba = nlohmann::json::array();
    for (std::size_t i = 0; i < entries; ++i) rgba.push_back({value, value, value, value});
    return {{"resolution", {4, 1}}, {"rgba", rgba}};
}

const std::filesystem::path volume() { return test::corpus("good/le.nii"); }

void skip_without_device(const test::CliResult& r) {
    if (r.code == 4 && !test::in_ci()) GTEST_SKIP() << "skipped: no usable Vulkan device: " << r.err;
}

}  // namespace

TEST(CliRender, WritesThePngAndTheReport) {
    const auto dir = test::scratch_dir();
    const auto r = run_vistf("render " + q(volume()) + " --tf ct-bone --size 64x48 -o " + q(dir / "out.png") + " --report " + q(dir / "r.json"));
    skip_without_device(r);
    ASSERT_EQ(r.code, 0) << r.err;
    std::uint32_t w = 0, h = 0;
    read_png_rgba(dir / "out.png", w, h);
    EXPECT_EQ(w, 64u);
    EXPECT_EQ(h, 48u);
    const auto j = nlohmann::json::parse(test::slurp(dir / "r.json"));
    for (const char* key : {"read", "prepare", "upload", "render", "write", "total"}) EXPECT_TRUE(j["timings_s"].contains(key)) << key;
    EXPECT_EQ(j["size"], nlohmann::json::array({64, 48}));
    // Numbers as what they mean: counts as integers, no float noise (-100.00000000000007).
    EXPECT_TRUE(j["dims"][0].is_number_integer());
    EXPECT_TRUE(j["seed"].is_number_integer());
    const std::string text = test::slurp(dir / "r.json");
    EXPECT_FALSE(std::regex_search(text, std::regex("[0-9]\\.[0-9]{14,}"))) << text;
    // How the preset was fitted and how the volume faces the camera.
    EXPECT_TRUE(j["tf_fit"].contains("units"));
    EXPECT_FALSE(j["view_frame"].get<std::string>().empty());
}

TEST(CliRender, PresetsReadHounsfieldUnitsAndViewsFollowTheFilesOrientation) {
    const auto ct = test::shared_data("ct/totalseg/example_ct_sm.nii.gz");
    VISTF_REQUIRE_SHARED(ct);
    const auto dir = test::scratch_dir();
    const auto r = run_vistf("render " + q(ct) + " --tf ct-bone --size 32x32 --view +y -o " + q(dir / "b.png") + " --report " + q(dir / "b.json"));
    skip_without_device(r);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(test::slurp(dir / "b.json"));
    EXPECT_EQ(j["tf_fit"]["units"], "hounsfield");
    EXPECT_EQ(j["intensity_domain"], nlohmann::json::array({-1024, 3071}));
    EXPECT_NE(j["view_frame"].get<std::string>().find("patient axes"), std::string::npos);
    const auto forced = run_vistf("render " + q(ct) + " --tf ct-bone --tf-units range --up -z --flip x --size 32x32 -o " + q(dir / "r.png") + " --report " + q(dir / "r.json"));
    ASSERT_EQ(forced.code, 0) << forced.err;
    const auto jr = nlohmann::json::parse(test::slurp(dir / "r.json"));
    EXPECT_EQ(jr["tf_fit"]["units"], "range");
    EXPECT_EQ(jr["view_frame"], "grid axes, -z up (--up), x flipped (--flip)");
    for (const auto& [opt, needle] : std::vector<std::pair<std::string, std::string>>{{"--tf-units kelvin", "--tf-units"}, {"--up z", "--up"}, {"--flip w", "--flip"}}) {
        const auto bad = run_vistf("render " + q(ct) + " --tf ct-bone " + opt + " -o " + q(dir / "x.png"));
        EXPECT_EQ(bad.code, 2) << opt;
        EXPECT_NE(bad.err.find(needle), std::string::npos) << bad.err;
        EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
    }
}

TEST(CliRender, SeveralViewsGiveOneImageEachAndASheet) {
    const auto dir = test::scratch_dir();
    const auto r = run_vistf("render " + q(volume()) + " --tf ct-bone --size 32x32 --views all6 -o " + q(dir / "v.png"));
    skip_without_device(r);
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* s : {"px", "mx", "py", "my", "pz", "mz"}) EXPECT_TRUE(std::filesystem::exists(dir / ("v_" + std::string(s) + ".png"))) << s;
    std::uint32_t w = 0, h = 0;
    read_png_rgba(dir / "v.png", w, h);
    EXPECT_EQ(w, 3 * 32u + 4 * 4);
    EXPECT_EQ(h, 2 * 32u + 3 * 4);
    // --views N as auto-tf takes it: 6 is all6; another count spreads N viewpoints on a sphere.
    const auto six = run_vistf("render " + q(volume()) + " --tf ct-bone --size 32x32 --views 6 -o " + q(dir / "s.png"));
    ASSERT_EQ(six.code, 0) << six.err;
    EXPECT_TRUE(std::filesystem::exists(dir / "s_mz.png"));
    const auto three = run_vistf("render " + q(volume()) + " --tf ct-bone --size 32x32 --views 3 -o " + q(dir / "t.png") + " --report " + q(dir / "t.json"));
    ASSERT_EQ(three.code, 0) << three.err;
    for (const char* s : {"v1", "v2", "v3"}) EXPECT_TRUE(std::filesystem::exists(dir / ("t_" + std::string(s) + ".png"))) << s;
    EXPECT_FALSE(std::filesystem::exists(dir / "t_v4.png"));
    for (const char* bad : {"0", "all7", "--view +x --views 3"}) {
        const std::string opt = std::string(bad).starts_with("--") ? bad : std::string("--views ") + bad;
        const auto r2 = run_vistf("render " + q(volume()) + " --tf ct-bone " + opt + " -o " + q(dir / "bad.png"));
        EXPECT_EQ(r2.code, 2) << bad << ": " << r2.err;
        EXPECT_NE(r2.err.find("--view"), std::string::npos) << r2.err;
    }
}

TEST(CliRender, ExposureBrightensADimTfAndLeavesGainOneAsRendered) {
    // A faint TF (opacity 0.02): automatic exposure raises the gain and the foreground's
    // brightness; --exposure 1 shows it as rendered. The report says which gain was used.
    const auto dir = test::scratch_dir();
    nlohmann::json rgba = nlohmann::json::array();
    for (int i = 0; i < 4; ++i) rgba.push_back({1.0, 1.0, 1.0, 0.03});
    const auto faint = write_tf(dir, "faint.json", {{"resolution", {4, 1}}, {"rgba", rgba}});
    const std::string base = "render " + q(volume()) + " --tf " + q(faint) + " --size 48x48 --reference ";
    const auto a = run_vistf(base + "-o " + q(dir / "auto.png") + " --report " + q(dir / "auto.json"));
    ASSERT_EQ(a.code, 0) << a.err;
    const auto g1 = run_vistf(base + "--exposure 1 -o " + q(dir / "one.png") + " --report " + q(dir / "one.json"));
    ASSERT_EQ(g1.code, 0) << g1.err;
    const auto ja = nlohmann::json::parse(test::slurp(dir / "auto.json")), j1 = nlohmann::json::parse(test::slurp(dir / "one.json"));
    EXPECT_EQ(j1["exposure_gain"], 1.0);
    EXPECT_GT(ja["exposure_gain"].get<double>(), 1.0);
    EXPECT_GT(ja["foreground_luma"].get<double>(), j1["foreground_luma"].get<double>() + 10);
}

TEST(CliRender, ReferenceRendererNeedsNoDevice) {
    const auto dir = test::scratch_dir();
    const auto r = run_vistf("--device no-such-gpu render " + q(volume()) + " --tf ct-bone --size 16x16 --reference -o " + q(dir / "o.png"));
    EXPECT_EQ(r.code, 0) << r.err;
}

TEST(CliRender, ABadTfFileExits3AsEveryBadInputFileDoesAndWritesNothing) {
    const auto dir = test::scratch_dir();
    const auto out = dir / "out.png";
    const auto wrong_shape = write_tf(dir, "shape.json", one_d_tf(3, 0.5));
    const auto out_of_range = write_tf(dir, "range.json", one_d_tf(4, 1.5));
    const auto not_json = dir / "broken.json";
    std::ofstream(not_json) << "{ \"rgba\": [";
    for (const auto& [tf, fragment] : std::vector<std::pair<std::filesystem::path, std::string>>{
             {wrong_shape, "entries"}, {out_of_range, "outside [0, 1]"}, {not_json, "not valid JSON"}}) {
        const auto r = run_vistf("render " + q(volume()) + " -o " + q(out) + " --tf " + q(tf));
        EXPECT_EQ(r.code, 3) << tf << ": " << r.err;
        EXPECT_NE(r.err.find(tf.filename().string()), std::string::npos) << "names the file: " << r.err;
        EXPECT_NE(r.err.find(fragment), std::string::npos) << r.err;
        EXPECT_FALSE(std::filesystem::exists(out));
    }
}

TEST(CliRender, BadInputExits2AndWritesNothing) {
    const auto dir = test::scratch_dir();
    const auto out = dir / "out.png";
    const std::string base = "render " + q(volume()) + " -o " + q(out) + " ";
    const std::pair<std::string, std::string> cases[] = {
        {"--tf no-such-preset", "neither a file nor a preset"},
        {"--tf ct-bone --view +w", "unknown view"},
        {"--tf ct-bone --size 0x64", "--size"},
        {"--tf ct-bone --size 64", "--size"},
        {"--tf ct-bone --size 16384x16384", "maxStorageBufferRange"},  // 4 GiB: over any device's 32-bit range
        {"--tf ct-bone --step 0", "--step"},
        {"--tf ct-bone --shading maybe", "--shading"},
        {"--tf ct-bone --exposure 0", "--exposure"},
        {"--tf ct-bone --exposure bright", "--exposure"},
        {"--tf ct-bone --exposure 65", "--exposure"},
        {"", "--tf"},
    };
    for (const auto& [args, fragment] : cases) {
        const auto r = run_vistf(base + args);
        if (r.code == 4 && !test::in_ci()) continue;  // the size check needs a device
        EXPECT_EQ(r.code, 2) << args << ": " << r.err;
        EXPECT_NE(r.err.find(fragment), std::string::npos) << args << ": " << r.err;
        EXPECT_FALSE(std::filesystem::exists(out)) << args << " wrote an output";
    }
}
