// `vistf attention ...` from the command line: real OSIE and EyeLink data where present, the
// hand-written ASC fixture otherwise, and the bad-input contract (exit code, message, no
// output overwritten).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>

#include "compute/attention/image_files.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/run_cli.hpp"

using namespace vistf;
using test::run_vistf;

namespace {

using test::q;
using test::osie;

/// Two 400 x 300 stimuli named as the fixture's IMAGE messages (a.png, b.png).
void write_fixture_stimuli(const std::filesystem::path& dir) {
    for (const char* name : {"a.png", "b.png"}) {
        attention::RgbImage img;
        img.width = 400;
        img.height = 300;
        img.rgb.assign(3 * 400 * 300, 0.4f);
        attention::write_rgb_png(dir / name, img);
    }
}

using test::read_json;

}  // namespace

TEST(CliAttention, FixmapOfOsie1001MatchesTheReferenceAndReportsCounts) {
    VISTF_REQUIRE_SHARED(osie("osie1001_fixmap_fc8.png"));
    const auto dir = test::scratch_dir();
    const auto r = run_vistf("attention fixmap --fixations " + q(osie("osie_fixations_1001-1011.csv")) + " --image " + q(osie("1001.jpg")) + " -o " +
                             q(dir / "map.png") + " --overlay " + q(dir / "over.png") + " --report " + q(dir / "r.json"));
    ASSERT_EQ(r.code, 0) << r.err;
    const auto ours = attention::read_grey_map(dir / "map.png"), ref = attention::read_grey_map(osie("osie1001_fixmap_fc8.png"));
    ASSERT_TRUE(ours.same_size(ref));
    double worst = 0;
    for (std::size_t i = 0; i < ref.size(); ++i) worst = std::max(worst, std::abs(ours.v[i] - ref.v[i]));
    EXPECT_LE(worst, 1e-3);
    const auto j = read_json(dir / "r.json");
    EXPECT_EQ(j["fixations_read"], 1524);
    EXPECT_EQ(j["fixations_used"], 141);
    EXPECT_EQ(j["fixations_dropped"], 1383);
    EXPECT_EQ(j["dropped_by_reason"]["other_stimulus"], 1383);
    EXPECT_EQ(j["participants"].size(), 15u);
    EXPECT_EQ(j["per_trial"].size(), 165u);  // 11 images x 15 subjects
    EXPECT_FALSE(j.contains("per_eye"));  // the CSV has no eye column
    EXPECT_EQ(j["weighting"], "participants");
    EXPECT_EQ(j["fixation_parameters"]["eye"], "dominant");
    EXPECT_EQ(j["fixation_parameters"]["cutoff_cycles"], 8);
    EXPECT_EQ(j["outputs"].size(), 2u);
    // The overlay carries its colour bar on the right: hot at the top, grey at the bottom.
    const attention::RgbImage over = attention::read_rgb_image(dir / "over.png"), stim = attention::read_rgb_image(osie("1001.jpg"));
    ASSERT_GT(over.width, stim.width);
    ASSERT_EQ(over.height, stim.height);
    int bar_x = -1;  // the first column right of the stimulus that is not the white panel
    for (int x = stim.width; x < over.width && bar_x < 0; ++x)
        if (over.rgb[3 * (static_cast<std::size_t>(over.height / 2) * static_cast<std::size_t>(over.width) + static_cast<std::size_t>(x))] < 0.99f) bar_x = x;
    ASSERT_GE(bar_x, 0);
    auto pixel = [&](int x, int y) { return &over.rgb[3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(over.width) + static_cast<std::size_t>(x))]; };
    const float* hot = pixel(bar_x + 2, over.height / 6);
    const float* cold = pixel(bar_x + 2, over.height - over.height / 40 - 2);
    EXPECT_GT(hot[0], hot[2] + 0.2f);  // red over blue near the top
    EXPECT_NEAR(cold[0], cold[2], 0.1f);  // near grey at the bottom: transparent
}

TEST(CliAttention, ScoreReproducesTheBenchmarkValues) {
    VISTF_REQUIRE_SHARED(osie("osie1001_fixmap_fc8.png"));
    const auto dir = test::scratch_dir();
    const auto r = run_vistf("attention score --saliency " + q(osie("osie1001_gbvs_ittikochmap_resized16.png")) + " --fixations " +
                             q(osie("osie_fixations_1001-1011.csv")) + " --stimulus 1001.jpg --fixation-map " + q(osie("osie1001_fixmap_fc8.png")) +
                             " --seed 3 --report " + q(dir / "r.json"));
    ASSERT_EQ(r.code, 0) << r.err;
    const auto m = read_json(dir / "r.json")["metrics"];
    EXPECT_NEAR(m["auc_judd"].get<double>(), 0.643022, 1e-5);
    EXPECT_NEAR(m["nss"].get<double>(), 0.361208, 1e-5);
    EXPECT_NEAR(m["cc"].get<double>(), 0.186307, 1e-5);
    EXPECT_NEAR(m["sim"].get<double>(), 0.408121, 1e-5);
    EXPECT_NEAR(m["kl"].get<double>(), 1.187856, 1e-5);
    EXPECT_NEAR(m["auc_borji"].get<double>(), 0.586970, 0.01);
    EXPECT_NEAR(m["auc_shuffled"].get<double>(), 0.449801, 0.01);  // the other ten images' fixations
    EXPECT_TRUE(m.contains("ig"));
    EXPECT_EQ(read_json(dir / "r.json")["other_stimuli"], 10);
    // With the continuous map built from the fixations instead of the reference PNG.
    const auto r2 = run_vistf("attention score --saliency " + q(osie("osie1001_gbvs_ittikochmap_resized16.png")) + " --fixations " +
                              q(osie("osie_fixations_1001-1011.csv")) + " --image " + q(osie("1001.jpg")) + " --metrics cc,kl --report " + q(dir / "r2.json"));
    ASSERT_EQ(r2.code, 0) << r2.err;
    const auto m2 = read_json(dir / "r2.json")["metrics"];
    EXPECT_NEAR(m2["cc"].get<double>(), 0.186307, 1e-4);
    EXPECT_NEAR(m2["kl"].get<double>(), 1.187856, 1e-4);
    EXPECT_EQ(m2.size(), 2u);
}

TEST(CliAttention, SaliencyThenScoreOnOsie) {
    VISTF_REQUIRE_SHARED(osie("1001.jpg"));
    const auto dir = test::scratch_dir();
    const auto r = run_vistf("attention saliency --image " + q(osie("1001.jpg")) + " -o " + q(dir / "sal.png") + " --conspicuity --report " + q(dir / "s.json"));
    ASSERT_EQ(r.code, 0) << r.err;
    for (const char* f : {"sal.png", "sal_intensity.png", "sal_color.png", "sal_orientation.png"}) EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
    EXPECT_EQ(read_json(dir / "s.json")["fixations_read"], 0);
    const auto s = run_vistf("attention score --saliency " + q(dir / "sal.png") + " --fixations " + q(osie("osie_fixations_1001-1011.csv")) + " --image " +
                             q(osie("1001.jpg")) + " --metrics auc_judd,nss --report " + q(dir / "r.json"));
    ASSERT_EQ(s.code, 0) << s.err;
    const auto m = read_json(dir / "r.json")["metrics"];
    EXPECT_GE(m["auc_judd"].get<double>(), 0.643022);  // no worse than GBVS's Itti-Koch map
    EXPECT_GE(m["nss"].get<double>(), 0.361208);
}

TEST(CliAttention, EyelinkFixtureAoiAndRank) {
    const auto dir = test::scratch_dir();
    write_fixture_stimuli(dir);
    std::ofstream(dir / "aoi.json") << R"({"aois": [{"name": "centre", "importance": 2, "circle": [200, 150, 20]},
                                                   {"name": "corner", "polygon": [[0, 0], [40, 0], [40, 40], [0, 40]]}]})";
    const std::string fix = "--fixations " + q(test::corpus("gaze/good/tiny.asc")) + " --stimulus-msg 'IMAGE %s'";
    const auto f = run_vistf("attention fixmap " + fix + " --image " + q(dir / "a.png") + " -o " + q(dir / "map.png") + " --report " + q(dir / "f.json"));
    ASSERT_EQ(f.code, 0) << f.err;
    EXPECT_NE(f.err.find("unknown event type \"FOO\""), std::string::npos) << f.err;  // warnings are shown
    const auto fj = read_json(dir / "f.json");
    EXPECT_EQ(fj["fixations_read"], 4);
    EXPECT_EQ(fj["fixations_used"], 1);
    EXPECT_EQ(fj["dropped_by_reason"]["outside_stimulus"], 1);
    EXPECT_EQ(fj["per_eye"]["R"]["read"], 4);
    EXPECT_EQ(fj["per_trial"][0]["trial"], "T1");
    EXPECT_EQ(fj["per_trial"][0]["used"], 1);

    const auto a = run_vistf("attention aoi --map " + q(dir / "map.png") + " --aoi " + q(dir / "aoi.json") + " --report " + q(dir / "a.json"));
    ASSERT_EQ(a.code, 0) << a.err;
    const auto aj = read_json(dir / "a.json");
    // The one fixation sits at the stimulus centre: most attention there, little in the corner.
    EXPECT_GT(aj["aois"][0]["ap"].get<double>(), 10.0);
    EXPECT_LT(aj["aois"][1]["ap"].get<double>(), 0.1);
    EXPECT_NEAR(aj["Q"].get<double>(), 2 * aj["aois"][0]["ap"].get<double>() / 100 + aj["aois"][1]["ap"].get<double>() / 100, 1e-12);
    EXPECT_EQ(aj["q"], aj["Q"]);  // snake_case beside the old name

    // Drawn at twice the size from the screen's corner: screen (x, y) is stimulus (x, y) / 2.
    const auto k = run_vistf("attention rank " + fix + " --stimulus-offset 0,0 --stimulus-scale 2 --images " + q(dir / "a.png") + " " + q(dir / "b.png") + " --aoi " + q(dir / "aoi.json") +
                             " --csv " + q(dir / "rank.csv") + " --markdown " + q(dir / "rank.md") + " --report " + q(dir / "k.json") + " --overlays " + q(dir));
    ASSERT_EQ(k.code, 0) << k.err;
    // The overlays draw the AOIs scored: their outlines white over the grey stimulus.
    const attention::RgbImage over = attention::read_rgb_image(dir / "b_attention.png");
    const int stimulus_width = attention::read_rgb_image(dir / "b.png").width;
    EXPECT_GT(over.width, stimulus_width);  // the colour bar beside it
    std::size_t white = 0;
    for (int y = 0; y < over.height; ++y)
        for (int x = 0; x < stimulus_width; ++x) {
            const std::size_t i = 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(over.width) + static_cast<std::size_t>(x));
            white += over.rgb[i] == 1.0f && over.rgb[i + 1] == 1.0f && over.rgb[i + 2] == 1.0f;
        }
    EXPECT_GT(white, 200u);  // a circle of radius 20 and a 40 x 40 square
    const auto kj = read_json(dir / "k.json");
    ASSERT_EQ(kj["ranking"].size(), 2u);
    EXPECT_EQ(kj["outputs"].size(), 4u);  // two overlays, the CSV and the Markdown
    EXPECT_EQ(kj["fixation_parameters"]["stimulus_scale"], 2);
    EXPECT_NE(kj["ranking"][0]["image"].get<std::string>().find("a.png"), std::string::npos);  // a: fixation on the centre AOI
    EXPECT_EQ(kj["ranking"][0]["rank"], 1);
    EXPECT_EQ(kj["fixations_read"], 4);
    EXPECT_EQ(kj["fixations_used"], 2);  // a: (200, 150); b: (5, 5); the others fall outside
    EXPECT_NE(test::slurp(dir / "rank.csv").find("rank,image,fixations_used,participants,ap_centre,ap_corner,ap_outside,Q"), std::string::npos);
    EXPECT_NE(k.out.find("| rank | visualisation |"), std::string::npos);
}

TEST(CliAttention, RealEyelinkRecordingGivesAFixationMap) {
    const auto path = test::shared_attention("eyelink/bino250.asc.gz");
    VISTF_REQUIRE_SHARED(path);
    const auto dir = test::scratch_dir();
    attention::RgbImage screen;
    screen.width = 1024;
    screen.height = 768;
    screen.rgb.assign(3 * 1024 * 768, 0.5f);
    attention::write_rgb_png(dir / "screen.png", screen);
    const auto r = run_vistf("attention fixmap --fixations " + q(path) + " --image " + q(dir / "screen.png") + " --eye both -o " + q(dir / "map.png") +
                             " --weighting duration --report " + q(dir / "r.json"));
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = read_json(dir / "r.json");
    EXPECT_EQ(j["fixations_read"], 18);
    EXPECT_EQ(j["per_eye"]["L"]["read"], 9);
    EXPECT_EQ(j["per_eye"]["R"]["read"], 9);
    EXPECT_EQ(j["per_trial"].size(), 4u);
    EXPECT_EQ(j["weighting"], "duration");
}

TEST(CliAttention, BadInputFailsClearlyAndOverwritesNothing) {
    const auto dir = test::scratch_dir();
    write_fixture_stimuli(dir);
    std::ofstream(dir / "map.png") << "keep me";
    // A malformed ASC file: exit 3, file and line named, the existing output untouched.
    auto r = run_vistf("attention fixmap --fixations " + q(test::corpus("gaze/bad/asc_non_numeric.asc")) + " --image " + q(dir / "a.png") + " -o " + q(dir / "map.png"));
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("asc_non_numeric.asc: line 3"), std::string::npos) << r.err;
    EXPECT_EQ(test::slurp(dir / "map.png"), "keep me");
    // No fixation on the stimulus.
    r = run_vistf("attention fixmap --fixations " + q(test::corpus("gaze/good/tiny.asc")) + " --stimulus-msg 'IMAGE %s' --stimulus nothing.png --image " +
                  q(dir / "a.png") + " -o " + q(dir / "m2.png"));
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("no fixation falls on nothing.png"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "m2.png"));
    // Options out of range or unknown.
    r = run_vistf("attention fixmap --fixations " + q(test::corpus("gaze/good/tiny.asc")) + " --image " + q(dir / "a.png") + " -o " + q(dir / "m3.png") + " --eye middle");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("--eye"), std::string::npos) << r.err;
    r = run_vistf("attention fixmap --fixations " + q(test::corpus("gaze/good/tiny.asc")) + " --image " + q(dir / "a.png") + " -o " + q(dir / "a.png"));
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("would overwrite the input"), std::string::npos) << r.err;
    r = run_vistf("attention score --saliency " + q(dir / "a.png") + " --fixations " + q(test::corpus("gaze/good/tiny.asc")) + " --metrics auc,nss");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("unknown metric \"auc\""), std::string::npos) << r.err;
    r = run_vistf("attention saliency --image " + q(dir / "a.png") + " -o " + q(dir / "s.png") + " --model gbvs");
    EXPECT_EQ(r.code, 2);
    r = run_vistf("attention aoi --map " + q(dir / "map.png") + " --aoi " + q(dir / "none.json"));
    EXPECT_EQ(r.code, 3);
    std::ofstream(dir / "bad_aoi.json") << R"({"aois": [{"name": "x", "circle": [10, 10]}]})";
    r = run_vistf("attention aoi --map " + q(dir / "a.png") + " --aoi " + q(dir / "bad_aoi.json"));
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("bad_aoi.json: aois[0].circle must be [cx, cy, r]"), std::string::npos) << r.err;
    r = run_vistf("attention tally");
    EXPECT_EQ(r.code, 2);
}

TEST(CliAttention, AMisspeltOptionIsNamedAndHintsNameTheWholeCommand) {
    const auto dir = test::scratch_dir();
    // --fixation (singular): the typo is what is reported, not the missing --fixations.
    const auto typo = run_vistf("attention fixmap --fixation a.csv --image b.png -o " + q(dir / "m.png"));
    EXPECT_EQ(typo.code, 2);
    EXPECT_NE(typo.err.find("unknown option or extra argument \"--fixation\""), std::string::npos) << typo.err;
    EXPECT_NE(typo.err.find("see vistf attention fixmap --help"), std::string::npos) << typo.err;
    const auto missing = run_vistf("attention fixmap --image b.png -o " + q(dir / "m.png"));
    EXPECT_EQ(missing.code, 2);
    EXPECT_NE(missing.err.find("--fixations F... is required (see vistf attention fixmap --help)"), std::string::npos) << missing.err;
    const auto score = run_vistf("attention score --fixations a.csv");
    EXPECT_NE(score.err.find("see vistf attention score --help"), std::string::npos) << score.err;
}

TEST(CliAttention, ScoreOnSeveralStimuliNeedsOneNamedOrAllImages) {
    // The OSIE list holds 11 stimuli: without --image or --stimulus, score refuses to pool them
    // silently (exit 2, naming the options); --all-images pools them on purpose.
    VISTF_REQUIRE_SHARED(osie("1001.jpg"));
    const auto dir = test::scratch_dir();
    const auto fixations = q(osie("osie_fixations_1001-1011.csv"));
    const auto map = run_vistf("attention fixmap --fixations " + fixations + " --image " + q(osie("1001.jpg")) + " -o " + q(dir / "map.png"));
    ASSERT_EQ(map.code, 0) << map.err;
    const std::string base = "attention score --saliency " + q(dir / "map.png") + " --fixations " + fixations + " --metrics nss";
    const auto refused = run_vistf(base);
    EXPECT_EQ(refused.code, 2) << refused.err;
    EXPECT_NE(refused.err.find("hold 11 stimuli"), std::string::npos) << refused.err;
    EXPECT_NE(refused.err.find("--all-images"), std::string::npos) << refused.err;
    const auto pooled = run_vistf(base + " --all-images --report " + q(dir / "pooled.json"));
    EXPECT_EQ(pooled.code, 0) << pooled.err;
    // With an --image it is the grid, and every stimulus's fixations still count: a saliency map
    // of half the size scores on its own grid without the image and on the image's with it.
    attention::Map small(400, 300);
    for (auto& v : small.v) v = 0.5;
    attention::write_grey16_png(dir / "small.png", small);
    const std::string small_base = "attention score --saliency " + q(dir / "small.png") + " --fixations " + fixations + " --metrics nss --all-images";
    ASSERT_EQ(run_vistf(small_base + " --report " + q(dir / "small.json")).code, 0);
    const auto on_image = run_vistf(small_base + " --image " + q(osie("1001.jpg")) + " --report " + q(dir / "on_image.json"));
    EXPECT_EQ(on_image.code, 0) << on_image.err;
    EXPECT_EQ(read_json(dir / "small.json")["grid"], nlohmann::json({400, 300}));
    EXPECT_EQ(read_json(dir / "on_image.json")["grid"], nlohmann::json({800, 600}));
    EXPECT_EQ(read_json(dir / "on_image.json")["stimulus"], "");
    EXPECT_EQ(read_json(dir / "on_image.json")["fixations_used"], read_json(dir / "pooled.json")["fixations_used"]) << "every stimulus's, on 800 x 600";
    EXPECT_LT(read_json(dir / "small.json")["fixations_used"], read_json(dir / "pooled.json")["fixations_used"]) << "fewer fall on 400 x 300";
    // --stimulus names one, --all-images all: not both.
    const auto both = run_vistf(base + " --all-images --stimulus 1001.jpg");
    EXPECT_EQ(both.code, 2) << both.err;
    EXPECT_NE(both.err.find("give --stimulus or --all-images, not both"), std::string::npos) << both.err;
    const auto named = run_vistf(base + " --stimulus 1001.jpg");
    EXPECT_EQ(named.code, 0) << named.err;
    EXPECT_EQ(named.err.find("colour picture"), std::string::npos) << named.err;
    // The photograph given as the saliency map by mistake: a warning says so.
    const auto photo = run_vistf("attention score --saliency " + q(osie("1001.jpg")) + " --fixations " + fixations + " --stimulus 1001.jpg --metrics nss");
    EXPECT_EQ(photo.code, 0) << photo.err;
    EXPECT_NE(photo.err.find("is a colour picture"), std::string::npos) << photo.err;
}

TEST(CliAttention, RankWithAStimulusMessageThatNamesNoTrialIsAnError) {
    // Without a trial named by the message every image would get every fixation: identical
    // rows tied at rank 1. That is refused (exit 3), naming the pattern.
    const auto dir = test::scratch_dir();
    write_fixture_stimuli(dir);
    std::ofstream(dir / "aoi.json") << R"({"aois": [{"name": "centre", "circle": [200, 150, 20]}]})";
    const auto r = run_vistf("attention rank --fixations " + q(test::corpus("gaze/good/tiny.asc")) + " --stimulus-msg 'NO_SUCH %s' --images " + q(dir / "a.png") +
                             " " + q(dir / "b.png") + " --aoi " + q(dir / "aoi.json") + " --csv " + q(dir / "rank.csv"));
    EXPECT_EQ(r.code, 3) << r.err;
    EXPECT_NE(r.err.find("--stimulus-msg \"NO_SUCH %s\" matches no MSG line"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "rank.csv"));
    // Each image takes its own trials, so a --stimulus is refused (exit 2), naming it, before
    // any file is read (the fixation file named here does not exist).
    const auto named = run_vistf("attention rank --fixations " + q(dir / "none.asc") + " --stimulus-msg 'IMAGE %s' --stimulus a.png --images " +
                                 q(dir / "a.png") + " " + q(dir / "b.png") + " --aoi " + q(dir / "aoi.json") + " --csv " + q(dir / "rank.csv"));
    EXPECT_EQ(named.code, 2) << named.err;
    EXPECT_NE(named.err.find("--stimulus does not apply"), std::string::npos) << named.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "rank.csv"));
}
