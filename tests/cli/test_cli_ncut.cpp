// `vistf ncut` and `vistf igm-histogram` from the command line.
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/io/map_io.hpp"
#include "engine/render/image_io.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/run_cli.hpp"

using namespace vistf;
using test::run_vistf;

namespace {
using test::q;
}  // namespace

TEST(CliNcut, SegmentsACsvMapAndReports) {
    const auto dir = test::scratch_dir();
    std::ofstream csv(dir / "map.csv");
    for (int y = 0; y < 20; ++y) {
        for (int x = 0; x < 30; ++x) csv << (x ? "," : "") << (x < 15 ? 0.0 : 5.0) + 0.01 * ((x * 7 + y * 3) % 5);
        csv << "\n";
    }
    csv.close();
    const auto r = run_vistf("ncut " + q(dir / "map.csv") + " --k 2 -o " + q(dir / "labels.png") + " --overlay " + q(dir / "over.png") + " --report " + q(dir / "r.json"));
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(test::slurp(dir / "r.json"));
    // The overlay: the map in grey, the cut between the halves (x = 14 | 15) in red, closed.
    std::uint32_t ow = 0, oh = 0;
    const auto over = read_png_rgba(dir / "over.png", ow, oh);
    ASSERT_EQ(ow, 30u);
    for (std::uint32_t y = 0; y < 20; ++y)
        for (std::uint32_t x : {14u, 15u}) EXPECT_EQ(over[4 * (y * 30 + x)], 230) << x << ", " << y;
    EXPECT_EQ(over[4 * (5 * 30 + 3)], over[4 * (5 * 30 + 3) + 1]);  // grey away from the cut
    EXPECT_EQ(j["outputs"].size(), 3u);
    EXPECT_EQ(j["segment_sizes"].size(), 2u);
    EXPECT_EQ(j["segment_sizes"][0].get<int>() + j["segment_sizes"][1].get<int>(), 600);
    for (const char* t : {"affinity", "eigen", "discretize", "refine", "total"}) EXPECT_TRUE(j["timings_s"].contains(t)) << t;
    EXPECT_TRUE(j["ncut_value"].is_number());
    EXPECT_EQ(j["eigen_method"], "shift-invert");  // R = 1: the sparse factor stays small
    for (const char* f : {"eigen_residual", "edges", "peak_memory_bytes", "process_peak_rss_bytes", "restarts", "ncut_before_refine",
                          "separated_parts", "detached_pixels"})
        EXPECT_TRUE(j.contains(f)) << f;
    EXPECT_LE(j["ncut_value"].get<double>(), j["ncut_before_refine"].get<double>() + 1e-12);
    const io::Map2D labels = io::read_map(dir / "labels.csv");
    EXPECT_EQ(labels.width, 30);
    EXPECT_EQ(labels.height, 20);
    EXPECT_NE(labels.values[0], labels.values[29]);
    EXPECT_TRUE(std::filesystem::exists(dir / "labels.png"));
}

TEST(CliNcut, NpyRoundTripAndBadInput) {
    const auto dir = test::scratch_dir();
    io::Map2D m{16, 8, std::vector<float>(128)};
    for (int i = 0; i < 128; ++i) m.values[static_cast<std::size_t>(i)] = (i % 16) < 8 ? 0.f : 1.f;
    io::write_npy(dir / "m.npy", m);
    EXPECT_EQ(io::read_map(dir / "m.npy").values, m.values);
    EXPECT_EQ(run_vistf("ncut " + q(dir / "m.npy") + " --k 2 -o " + q(dir / "l.png")).code, 0);
    EXPECT_EQ(run_vistf("ncut " + q(dir / "m.npy") + " --k 500 -o " + q(dir / "l2.png")).code, 2);
    EXPECT_FALSE(std::filesystem::exists(dir / "l2.png"));
    EXPECT_EQ(run_vistf("ncut " + q(dir / "m.npy") + " --k 2 --method spectral -o " + q(dir / "l3.png")).code, 2);
    const auto bad_solver = run_vistf("ncut " + q(dir / "m.npy") + " --k 2 --eigen-method arpack -o " + q(dir / "l3.png"));
    EXPECT_EQ(bad_solver.code, 2);
    EXPECT_NE(bad_solver.err.find("--eigen-method"), std::string::npos) << bad_solver.err;
    EXPECT_EQ(run_vistf("ncut " + q(dir / "m.npy") + " --k 2 --restarts 0 -o " + q(dir / "l3.png")).code, 2);
    EXPECT_EQ(run_vistf("ncut " + q(dir / "m.npy") + " --k 2 --tolerance 2 -o " + q(dir / "l3.png")).code, 2);
    EXPECT_FALSE(std::filesystem::exists(dir / "l3.png"));
    std::ofstream(dir / "bad.csv") << "1,2,3\n4,5\n";
    const auto r = run_vistf("ncut " + q(dir / "bad.csv") + " --k 2 -o " + q(dir / "l4.png"));
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("line 2"), std::string::npos) << r.err;
    std::ofstream(dir / "bad.npy") << "\x93NUMPY garbage";
    EXPECT_EQ(run_vistf("ncut " + q(dir / "bad.npy") + " --k 2 -o " + q(dir / "l5.png")).code, 3);
}

TEST(CliNcut, IgmHistogramOfAVolume) {
    const auto dir = test::scratch_dir();
    const auto r = run_vistf("igm-histogram " + q(test::corpus("good/le.nii")) + " --bins 16x8 -o " + q(dir / "h.npy") + " --png " + q(dir / "h.png"));
    ASSERT_EQ(r.code, 0) << r.err;
    const io::Map2D h = io::read_map(dir / "h.npy");
    EXPECT_EQ(h.width, 16);
    EXPECT_EQ(h.height, 8);
    double voxels = 0;
    for (float v : h.values) voxels += std::expm1(v);
    EXPECT_NEAR(voxels, 24.0, 1e-3);  // every voxel of the 4 x 3 x 2 fixture counted once
    std::uint32_t pw = 0, ph = 0;
    const auto png = read_png_rgba(dir / "h.png", pw, ph);
    EXPECT_GE(pw, 32u);  // two pixels per bin, and the axes' margins when there is a font
    EXPECT_GE(ph, 16u);
    EXPECT_EQ(png.size(), 4u * pw * ph);
}

TEST(CliAutoTf, WritesATfAndReportsTheDivergence) {
    const auto dir = test::scratch_dir();
    const auto r = run_vistf("auto-tf " + q(test::corpus("good/sform.nii")) + " --iterations 3 -o " + q(dir / "tf.json") + " --report " + q(dir / "r.json"));
    if (r.code == 4 && !std::getenv("CI")) GTEST_SKIP() << "skipped: no usable Vulkan device: " << r.err;
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(test::slurp(dir / "r.json"));
    EXPECT_EQ(j["js_divergence"].size(), 4u);
    // The TF written is the one after the opacity level, and its D_JS is no worse than Newton's.
    EXPECT_GE(j["opacity_scale"].get<double>(), 1.0);
    EXPECT_LE(j["js_divergence_shown"].get<double>(), j["js_divergence"].back().get<double>());
    for (const char* t : {"histogram", "optimization", "ncut", "color", "total"}) EXPECT_TRUE(j["timings_s"].contains(t)) << t;
    const auto tf = nlohmann::json::parse(test::slurp(dir / "tf.json"));
    EXPECT_EQ(tf["resolution"], nlohmann::json::array({256, 16}));
    EXPECT_EQ(tf["rgba"].size(), 256u * 16u);
    EXPECT_TRUE(tf["provenance"].contains("parameters"));
    for (const char* image : {"tf_histogram.png", "tf_visibility.png", "tf_convergence.png"})
        EXPECT_TRUE(std::filesystem::exists(dir / image)) << image;
    // One outputs list, as every command's report has: the TF and the pictures.
    ASSERT_EQ(j["outputs"].size(), 4u);
    EXPECT_EQ(j["outputs"][0], (dir / "tf.json").string());
    EXPECT_EQ(run_vistf("auto-tf " + q(test::corpus("good/sform.nii")) + " --target nope -o " + q(dir / "x.json")).code, 2);
    EXPECT_EQ(run_vistf("auto-tf " + q(test::corpus("good/sform.nii")) + " --prior-int 300 -o " + q(dir / "x.json")).code, 2);
    EXPECT_FALSE(std::filesystem::exists(dir / "x.json"));
    EXPECT_EQ(run_vistf("auto-tf " + q(test::corpus("good/sform.nii")) + " --step-rule sideways -o " + q(dir / "x.json")).code, 2);
    const auto low = run_vistf("auto-tf " + q(test::corpus("good/sform.nii")) + " --opacity-scale 0.5 -o " + q(dir / "x.json"));
    EXPECT_EQ(low.code, 2);
    EXPECT_NE(low.err.find("--opacity-scale"), std::string::npos) << low.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "x.json"));
    // --opacity-scale 1 keeps Newton's TF: what is shown is what Newton reached.
    ASSERT_EQ(run_vistf("auto-tf " + q(test::corpus("good/sform.nii")) + " --iterations 3 --opacity-scale 1 -o " + q(dir / "one.json") + " --report " +
                        q(dir / "one_r.json"))
                  .code,
              0);
    const auto j1 = nlohmann::json::parse(test::slurp(dir / "one_r.json"));
    EXPECT_EQ(j1["opacity_scale"], 1.0);
    EXPECT_EQ(j1["js_divergence_shown"], j1["js_divergence"].back());
}

TEST(CliAutoTf, CompareRendersTheSixVariants) {
    const auto dir = test::scratch_dir();
    const auto r = run_vistf("auto-tf --compare " + q(test::corpus("good/sform.nii")) + " --iterations 2 -o " + q(dir / "sheet.png") + " --report " + q(dir / "r.json"));
    if (r.code == 4 && !std::getenv("CI")) GTEST_SKIP() << "skipped: no usable Vulkan device: " << r.err;
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(test::slurp(dir / "r.json"));
    ASSERT_EQ(j["compare"].size(), 6u);
    EXPECT_EQ(j["outputs"], nlohmann::json::array({(dir / "sheet.png").string()}));
    const char* expected[] = {"int", "gmag", "occ-int", "occ-gmag", "prop-int", "prop-gmag"};
    for (std::size_t i = 0; i < 6; ++i) {
        EXPECT_EQ(j["compare"][i]["target"], expected[i]);
        EXPECT_EQ(j["compare"][i]["js_divergence"].size(), i < 4 ? 3u : 0u);  // the baselines are not optimised
        EXPECT_TRUE(j["compare"][i]["js_divergence_to_int_target"].is_number());
    }
    std::uint32_t w = 0, h = 0;
    read_png_rgba(dir / "sheet.png", w, h);
    EXPECT_EQ(w, 3 * 384 + 4 * 4);  // 3 x 2 tiles of 384 px with 4 px gaps
    EXPECT_EQ(h, 2 * 384 + 3 * 4);
}

TEST(CliAutoTf, InterruptStopsAndWritesNothing) {
    // 1000 Newton iterations take minutes: the interrupt lands while they run (or while the
    // volume is read), and the command stops with exit 130 leaving no output behind.
    const auto dir = test::scratch_dir();
    const auto path = test::shared_data("ct/engine.nii.gz");
    VISTF_REQUIRE_SHARED(path);
    const auto r = run_vistf("auto-tf " + q(path) + " --iterations 1000 -o " + q(dir / "tf.json") + " --report " + q(dir / "r.json") + " --render " +
                                 q(dir / "view.png"),
                             // --foreground: timeout signals vistf alone. Without it, it also signals its
                             // process group, and a second SIGINT that arrives after the first was
                             // handled ends vistf at once (as a second Ctrl-C should): a flaky run
                             // under load, exit 130 without the "cancelled" message.
                             "timeout --foreground -s INT --preserve-status 4");
    if (r.code == 4 && !std::getenv("CI")) GTEST_SKIP() << "skipped: no usable Vulkan device: " << r.err;
    EXPECT_EQ(r.code, 130) << r.err;
    EXPECT_NE(r.err.find("cancelled"), std::string::npos) << r.err;
    EXPECT_TRUE(std::filesystem::is_empty(dir)) << "something was written";
}

TEST(CliAutoTf, ParameterOutOfRangeNamesTheOption) {
    const auto dir = test::scratch_dir();
    const auto r = run_vistf("auto-tf " + q(test::corpus("good/sform.nii")) + " --views 0 -o " + q(dir / "tf.json"));
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("--views"), std::string::npos) << r.err;
    EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(CliNcut, WideRadiusOnARealHistogram) {
    // The case: engine's 256 x 256 log IGM histogram at R = 5, where the sparse factor
    // fills in: matrix-free Lanczos, residuals within the tolerance, refinement never worse.
    const auto path = test::shared_data("ct/engine.nii.gz");
    VISTF_REQUIRE_SHARED(path);
    const auto dir = test::scratch_dir();
    ASSERT_EQ(run_vistf("--quiet igm-histogram " + q(path) + " -o " + q(dir / "h.npy")).code, 0);
    const auto r = run_vistf("--quiet ncut " + q(dir / "h.npy") + " --k 10 --radius 5 -o " + q(dir / "l.png") + " --report " + q(dir / "r.json"));
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(test::slurp(dir / "r.json"));
    EXPECT_EQ(j["eigen_method"], "lanczos");
    EXPECT_LE(j["eigen_residual"].get<double>(), 1e-3);
    EXPECT_EQ(j["edges"].get<long>(), 5154128);  // pixels at 0 < d <= 5 on a full 256 x 256 grid
    EXPECT_EQ(j["segment_sizes"].size(), 10u);
    EXPECT_LE(j["ncut_value"].get<double>(), j["ncut_before_refine"].get<double>());
    // Yu-Shi's rounding alone gave 0.317 here; with restarts and refinement it is lower.
    EXPECT_LT(j["ncut_value"].get<double>(), 0.316);
    EXPECT_GT(j["peak_memory_bytes"].get<double>(), 20e6);
}
