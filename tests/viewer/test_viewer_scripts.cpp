// build/vistf-viewer run by scripts under Xvfb on lavapipe, with Vulkan validation on: the
// screenshots must show the panel, the 3-D view and the slices, change as the camera moves,
// and survive resizing, bad files and closing during work. A validation message or a failed
// script expectation makes the viewer exit 1, which fails the test.
#include <cstdlib>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "compute/cluster/session.hpp"
#include "engine/render/image_io.hpp"
#include "engine/tf/transfer_function.hpp"
#include "compute/rules/rule_template.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/rules_phantom.hpp"
#include "tests/support/run_cli.hpp"
#include "tests/viewer/viewer_runner.hpp"

namespace vistf::test {
namespace {

constexpr int kPanel = 380;  // ui/viewer/layout.hpp kPanelWidth

struct Shot {
    std::uint32_t width = 0, height = 0;
    std::vector<std::uint8_t> rgba;
    /// Fraction of pixels in [x0, x1) x [y0, y1) brighter than `grey` (any channel).
    double lit(std::uint32_t x0, std::uint32_t y0, std::uint32_t x1, std::uint32_t y1, int grey = 40) const {
        std::size_t n = 0, on = 0;
        for (std::uint32_t y = y0; y < y1 && y < height; ++y)
            for (std::uint32_t x = x0; x < x1 && x < width; ++x, ++n) {
                const std::uint8_t* p = rgba.data() + (std::size_t{y} * width + x) * 4;
                on += std::max({p[0], p[1], p[2]}) > grey;
            }
        return n ? double(on) / n : 0;
    }
    /// Mean absolute difference per channel against `o` over a region.
    double diff(const Shot& o, std::uint32_t x0, std::uint32_t y0, std::uint32_t x1, std::uint32_t y1) const {
        double s = 0;
        std::size_t n = 0;
        for (std::uint32_t y = y0; y < y1; ++y)
            for (std::uint32_t x = x0; x < x1; ++x)
                for (int c = 0; c < 3; ++c, ++n) s += std::abs(int(rgba[(std::size_t{y} * width + x) * 4 + c]) - int(o.rgba[(std::size_t{y} * width + x) * 4 + c]));
        return n ? s / n : 0;
    }
};

Shot read_shot(const std::filesystem::path& p) {
    Shot s;
    s.rgba = read_png_rgba(p, s.width, s.height);
    return s;
}

/// A loose comparison of a screenshot's views (right of the panel) with a golden one under
/// assets/golden/viewer (lavapipe draws the same pixels each run). VISTF_UPDATE_GOLDEN=1
/// rewrites it: look at it before committing.
void expect_like_golden(const std::filesystem::path& shot, const std::string& name) {
    const auto golden = source_dir() / "assets" / "golden" / "viewer" / name;
    if (const char* u = std::getenv("VISTF_UPDATE_GOLDEN"); u && std::string(u) == "1") {
        std::filesystem::create_directories(golden.parent_path());
        std::filesystem::copy_file(shot, golden, std::filesystem::copy_options::overwrite_existing);
        return;
    }
    ASSERT_TRUE(std::filesystem::exists(golden)) << golden;
    const Shot s = read_shot(shot), g = read_shot(golden);
    ASSERT_EQ(g.width, s.width);
    ASSERT_EQ(g.height, s.height);
    EXPECT_LT(s.diff(g, kPanel, 0, s.width, s.height), 1.0) << "the views differ from " << golden;
}

TEST(Viewer, OpensAVolumeAndShowsPanelViewAndSlices) {
    VISTF_REQUIRE_XVFB();
    const auto vol = shared_data("sim/neghip.slc");
    VISTF_REQUIRE_SHARED(vol);
    const auto dir = scratch_dir();
    const auto shot = dir / "shot.png";
    const auto r = run_viewer(dir, "[{\"open\": " + json_str(vol) + "}, {\"expect\": {\"error\": false}}, {\"screenshot\": " + json_str(shot) + "}]");
    ASSERT_EQ(r.code, 0) << r.err;
    const Shot s = read_shot(shot);
    ASSERT_EQ(s.width, 1000u);
    ASSERT_EQ(s.height, 700u);
    const std::uint32_t strip = std::min((1000u - kPanel) / 3, 700u / 3), view_h = 700 - strip;
    EXPECT_GT(s.lit(0, 0, kPanel, 700, 90), 0.02) << "the panel (text, widgets) is missing";
    EXPECT_GT(s.lit(kPanel, 0, 1000, view_h), 0.05) << "the 3-D view shows no volume";
    for (int i = 0; i < 3; ++i) {
        const std::uint32_t x0 = kPanel + i * ((1000 - kPanel) / 3);
        EXPECT_GT(s.lit(x0, view_h, x0 + (1000 - kPanel) / 3, 700), 0.05) << "slice " << i << " is blank";
    }
    // The panel is left out: its status line holds the data's path, whose length moves what
    // follows.
    expect_like_golden(shot, "neghip_open.png");
}

TEST(Viewer, TheViewChangesWhenTheCameraMovesAndThePanelDoesNot) {
    VISTF_REQUIRE_XVFB();
    const auto vol = shared_data("sim/neghip.slc");
    VISTF_REQUIRE_SHARED(vol);
    const auto dir = scratch_dir();
    const auto a = dir / "a.png", b = dir / "b.png", c = dir / "c.png";
    const auto r = run_viewer(dir, "[{\"open\": " + json_str(vol) + "}, {\"screenshot\": " + json_str(a) + "}, {\"drag\": {\"dx\": 150, \"dy\": 40}}, {\"screenshot\": " +
                                       json_str(b) + "}, {\"camera\": {\"view\": \"+x\"}}, {\"scroll\": 3}, {\"screenshot\": " + json_str(c) + "}]");
    ASSERT_EQ(r.code, 0) << r.err;
    const Shot sa = read_shot(a), sb = read_shot(b), sc = read_shot(c);
    const std::uint32_t view_h = 700 - std::min((1000u - kPanel) / 3, 700u / 3);
    EXPECT_GT(sa.diff(sb, kPanel, 0, 1000, view_h), 2.0) << "orbiting did not change the 3-D view";
    EXPECT_GT(sb.diff(sc, kPanel, 0, 1000, view_h), 2.0) << "an axis view and zoom did not change it";
    EXPECT_LT(sa.diff(sb, kPanel, view_h, 1000, 700), 0.01) << "the slices moved with the camera";
    // Only the slider values of the view section change in the panel.
    EXPECT_LT(sa.diff(sb, 0, 0, kPanel, 700), 3.0);
}

TEST(Viewer, RunsAutoTfFromItsPanelWithProgressAndShowsTheSegmentedHistogram) {
    VISTF_REQUIRE_XVFB();
    const auto vol = shared_data("sim/neghip.slc");
    VISTF_REQUIRE_SHARED(vol);
    const auto dir = scratch_dir();
    const auto before = dir / "before.png", after = dir / "after.png", tf = dir / "tf.json";
    const auto r = run_viewer(dir, "[{\"open\": " + json_str(vol) + "}, {\"panel\": \"auto-tf\"}, {\"set\": {\"name\": \"iterations\", \"value\": 3}}, {\"screenshot\": " +
                                       json_str(before) + "}, {\"run\": \"auto-tf\"}, {\"wait\": \"auto-tf\"}, {\"expect\": {\"status\": \"auto TF done: D_JS\"}}, "
                                       "{\"save-tf\": " + json_str(tf) + "}, {\"screenshot\": " + json_str(after) + "}]");
    ASSERT_EQ(r.code, 0) << r.err;
    const Shot sb = read_shot(before), sa = read_shot(after);
    const std::uint32_t view_h = 700 - std::min((1000u - kPanel) / 3, 700u / 3);
    EXPECT_GT(sa.diff(sb, kPanel, 0, 1000, view_h), 2.0) << "the auto TF did not change the rendering";
    EXPECT_GT(sa.diff(sb, 0, 0, kPanel, 700), 5.0) << "the panel shows neither the D_JS curve nor the histogram";
    const TransferFunction saved = load_transfer_function(tf);
    EXPECT_TRUE(saved.is_2d());
    EXPECT_EQ(saved.provenance.value("input", ""), std::filesystem::absolute(vol).lexically_normal().string());  // absolute: found from any folder
    EXPECT_EQ(saved.provenance["parameters"]["opacity_scale"], "auto");  // the level is raised by default
}

TEST(Viewer, AutoTfKeepsNewtonsTfWhenTheOpacityLevelIsNotRaised) {
    VISTF_REQUIRE_XVFB();
    const auto vol = shared_data("sim/neghip.slc");
    VISTF_REQUIRE_SHARED(vol);
    const auto dir = scratch_dir();
    const auto tf = dir / "tf.json";
    const auto r = run_viewer(dir, "[{\"open\": " + json_str(vol) + "}, {\"panel\": \"auto-tf\"}, {\"set\": {\"name\": \"iterations\", \"value\": 2}}, "
                                   "{\"set\": {\"name\": \"raise-opacity\", \"value\": false}}, {\"run\": \"auto-tf\"}, {\"wait\": \"auto-tf\"}, "
                                   "{\"expect\": {\"status\": \"opacity scale 1.00\"}}, {\"save-tf\": " + json_str(tf) + "}]");
    ASSERT_EQ(r.code, 0) << r.err;
    const TransferFunction saved = load_transfer_function(tf);
    EXPECT_EQ(saved.provenance["parameters"]["opacity_scale"], 1.0);
    EXPECT_EQ(saved.provenance["opacity_scale"], 1.0);
    EXPECT_EQ(saved.provenance["js_divergence_shown"], saved.provenance["js_divergence"].back());
}

TEST(Viewer, TheTfEditorDrawsWidgetsAndCurvesOverTheHistogramAndSavesThem) {
    VISTF_REQUIRE_XVFB();
    const auto vol = shared_data("sim/neghip.slc");
    VISTF_REQUIRE_SHARED(vol);
    const auto dir = scratch_dir();
    const auto a = dir / "a.png", b = dir / "b.png", c = dir / "c.png", d = dir / "d.png", widgets = dir / "widgets.json", curve = dir / "curve.json";
    const auto r = run_viewer(dir, "[{\"open\": " + json_str(vol) + "}, {\"panel\": \"tf\"}, {\"screenshot\": " + json_str(a) + "}, "
                                   "{\"tf-widget\": {\"shape\": \"gaussian\", \"centre\": [0.5, 0.3], \"half_size\": [0.12, 0.25], \"rgba\": [1, 0.6, 0.3, 0.6]}}, "
                                   "{\"screenshot\": " + json_str(b) + "}, {\"tf-drag\": {\"from\": [0.5, 0.3], \"to\": [0.3, 0.3]}}, {\"save-tf\": " + json_str(widgets) + "}, "
                                   "{\"screenshot\": " + json_str(c) + "}, {\"tf-curve\": true}, {\"tf-click\": [0.4, 0.5]}, {\"save-tf\": " + json_str(curve) + "}, "
                                   "{\"screenshot\": " + json_str(d) + "}]");
    ASSERT_EQ(r.code, 0) << r.err;
    const Shot sa = read_shot(a), sb = read_shot(b), sc = read_shot(c), sd = read_shot(d);
    const std::uint32_t view_h = 700 - std::min((1000u - kPanel) / 3, 700u / 3);
    EXPECT_GT(sb.diff(sa, kPanel, 0, 1000, view_h), 2.0) << "a widget did not change the rendering";
    EXPECT_GT(sc.diff(sb, kPanel, 0, 1000, view_h), 2.0) << "dragging the widget did not change the rendering";
    EXPECT_GT(sd.diff(sc, kPanel, 0, 1000, view_h), 2.0) << "the curve did not change the rendering";
    EXPECT_GT(sb.diff(sa, 0, 0, kPanel, 700), 2.0) << "no canvas appeared in the panel";
    EXPECT_GT(sb.lit(0, 200, kPanel, 450, 60), 0.2) << "the canvas (histogram, TF, outline) is dark";
    const TransferFunction w = load_transfer_function(widgets);
    ASSERT_TRUE(w.is_2d());
    ASSERT_TRUE(w.widgets.is_array() && w.widgets.size() == 1) << w.widgets.dump();
    EXPECT_NEAR(w.widgets[0]["centre"][0].get<double>(), 0.3, 1e-9);
    EXPECT_NEAR(w.widgets[0]["centre"][1].get<double>(), 0.3, 1e-9);
    const TransferFunction cv = load_transfer_function(curve);
    EXPECT_FALSE(cv.is_2d());
    EXPECT_EQ(cv.control_points.size(), 4u) << "the click added a point to the 3 of a new curve";
}

TEST(Viewer, OpensAClusteringSessionAndShowsOrHidesItsClusters) {
    VISTF_REQUIRE_XVFB();
    const auto vol = shared_data("sim/neghip.slc");
    VISTF_REQUIRE_SHARED(vol);
    const auto dir = scratch_dir();
    const auto session = dir / "s.json";
    const auto made = run_vistf("--quiet cluster '" + vol.string() + "' -o '" + session.string() + "' --som 16 --clusters 5 --sample 0.2");
    ASSERT_EQ(made.code, 0) << made.err;
    const auto all = dir / "all.png", some = dir / "some.png", tf = dir / "tf.png", fused = dir / "fused.png", umatrix = dir / "umatrix.png";
    const auto r = run_viewer(dir, "[{\"open\": " + json_str(session) + "}, {\"expect\": {\"status\": \"5 clusters\"}}, {\"screenshot\": " + json_str(all) + "}, "
                                   "{\"cluster-toggle\": 1}, {\"cluster-toggle\": 2}, {\"cluster-toggle\": 3}, {\"set\": {\"name\": \"overview-alpha\", \"value\": 0.3}}, "
                                   "{\"screenshot\": " + json_str(some) + "}, {\"cluster-weight\": {\"cluster\": 4, \"weight\": 3}}, {\"expect\": {\"status\": \"weighting cluster 4\"}}, "
                                   "{\"wait\": \"clusters\"}, {\"expect\": {\"status\": \"moved\"}}, "
                                   "{\"cluster-save\": \"bright\"}, {\"wait\": \"clusters\"}, {\"expect\": {\"status\": \"saved structure\"}}, "
                                   "{\"cluster-toggle\": 4}, {\"cluster-save\": \"one\"}, {\"wait\": \"clusters\"}, "
                                   "{\"cluster-recolour\": {\"name\": \"one\", \"rgb\": [0, 1, 0], \"opacity\": 0.5}}, "
                                   "{\"cluster-rename\": {\"from\": \"bright\", \"to\": \"shell\"}}, {\"expect\": {\"error\": false}}, "
                                   "{\"cluster-fuse\": [\"shell\", \"one\"]}, {\"screenshot\": " + json_str(fused) + "}, "
                                   "{\"set\": {\"name\": \"show-clusters\", \"value\": false}}, {\"screenshot\": " + json_str(tf) + "}, "
                                   "{\"set\": {\"name\": \"som-u-matrix\", \"value\": true}}, {\"screenshot\": " + json_str(umatrix) + "}]");
    ASSERT_EQ(r.code, 0) << r.err;
    const Shot sa = read_shot(all), ss = read_shot(some), st = read_shot(tf);
    const std::uint32_t view_h = 700 - std::min((1000u - kPanel) / 3, 700u / 3);
    EXPECT_GT(sa.lit(kPanel, 0, 1000, view_h, 20), 0.05) << "the clusters' overview is blank";
    EXPECT_GT(ss.diff(sa, kPanel, 0, 1000, view_h), 1.0) << "hiding clusters did not change the view";
    EXPECT_GT(st.diff(ss, kPanel, 0, 1000, view_h), 1.0) << "going back to the TF did not change the view";
    EXPECT_GT(ss.diff(sa, 0, 0, kPanel, 700), 0.5) << "the SOM did not dim the hidden clusters";
    EXPECT_GT(read_shot(umatrix).diff(st, 0, 0, kPanel, 700), 0.5) << "the SOM is not drawn over its U-matrix";
    // The weight edit and the saved structure were written back into the session.
    const ClusterSession saved = load_session(session);
    EXPECT_FLOAT_EQ(saved.centres.weights[3], 3.0f);
    ASSERT_EQ(saved.structures.size(), 2u);
    EXPECT_EQ(saved.structures[0].name, "shell");  // renamed from "bright"
    EXPECT_EQ(saved.structures[0].clusters, (std::vector<int>{3, 4}));
    EXPECT_EQ(saved.structures[1].name, "one");
    EXPECT_EQ(saved.structures[1].clusters, (std::vector<int>{4}));
    EXPECT_EQ(saved.structures[1].rgb, (std::array<float, 3>{0, 1, 0}));  // recoloured
    EXPECT_FLOAT_EQ(saved.structures[1].opacity, 0.5f);
    // Fused: cluster 5 in structure one's green over shell's colours.
    const Shot sf = read_shot(fused);
    std::size_t green = 0;
    for (std::uint32_t y = 0; y < view_h; ++y)
        for (std::uint32_t x = kPanel; x < 1000; ++x) {
            const std::uint8_t* p = sf.rgba.data() + (std::size_t{y} * 1000 + x) * 4;
            green += p[1] > 60 && p[1] > p[0] + 30 && p[1] > p[2] + 30;
        }
    EXPECT_GT(green, 100u) << "the fused view does not show structure one in green";
    expect_like_golden(fused, "neghip_clusters_fused.png");
}

TEST(Viewer, ComparesTheSixVariantsAndShowsTheOneChosen) {
    VISTF_REQUIRE_XVFB();
    const auto dir = scratch_dir();
    const auto vol = corpus("good/sform.nii");
    const auto before = dir / "before.png", after = dir / "after.png", tf = dir / "gmag.json";
    const auto r = run_viewer(dir, "[{\"open\": " + json_str(vol) + "}, {\"panel\": \"auto-tf\"}, {\"set\": {\"name\": \"iterations\", \"value\": 2}}, "
                                   "{\"screenshot\": " + json_str(before) + "}, {\"run\": \"compare\"}, {\"wait\": \"auto-tf\"}, "
                                   "{\"expect\": {\"status\": \"compared the six variants\"}}, {\"use-variant\": \"gmag\"}, "
                                   "{\"expect\": {\"status\": \"auto TF (gmag)\"}}, {\"save-tf\": " + json_str(tf) + "}, {\"screenshot\": " + json_str(after) + "}]");
    ASSERT_EQ(r.code, 0) << r.err;
    const Shot sb = read_shot(before), sa = read_shot(after);
    EXPECT_GT(sa.diff(sb, 0, 0, kPanel, 700), 3.0) << "the panel shows neither the variants nor their sheet";
    const TransferFunction saved = load_transfer_function(tf);
    EXPECT_TRUE(saved.is_2d());
    EXPECT_EQ(saved.provenance.value("input", ""), std::filesystem::absolute(vol).lexically_normal().string());  // absolute: found from any folder
}

TEST(Viewer, LearnsRulesFromPaintedSlicesAndEnhancesWhatTheyFind) {
    VISTF_REQUIRE_XVFB();
    const auto dir = scratch_dir();
    write_rules_phantom(dir);
    const auto plain = dir / "plain.png", painted = dir / "painted.png", enhanced = dir / "enhanced.png", rules = dir / "rules.json";
    // Layout at 1000 x 700: the axial slice view is the first of the strip under the 3-D view.
    const std::uint32_t strip = std::min((1000u - kPanel) / 3, 700u / 3), view_h = 700 - strip;
    const std::uint32_t cx = kPanel + (1000 - kPanel) / 6, cy = view_h + strip / 2;  // its centre: the ball's
    const auto r = run_viewer(dir, "[{\"open\": " + json_str(dir / "p.nhdr") + "}, {\"panel\": \"rules\"}, {\"set\": {\"name\": \"rules-learn-unknown\", \"value\": 1}}]");
    EXPECT_NE(r.code, 0);  // an unknown setting fails before any window
    const auto run = run_viewer(dir, "[{\"open\": " + json_str(dir / "p.nhdr") + "}, {\"panel\": \"rules\"}, {\"rules-learn\": true}, {\"expect\": {\"error\": true}}, "
                                     "{\"screenshot\": " + json_str(plain) + "}, "
                                     "{\"rules-paint\": {\"slice\": 12, \"at\": [15.5, 15.5], \"radius\": 5.5}}, "
                                     "{\"rules-paint\": {\"slice\": 19, \"at\": [15.5, 15.5], \"radius\": 5.5}}, "
                                     "{\"set\": {\"name\": \"slice-z\", \"value\": 16}}, {\"set\": {\"name\": \"rules-brush\", \"value\": 6.5}}, {\"rules-click\": [" + std::to_string(cx) + ", " + std::to_string(cy) + "]}, "
                                     "{\"screenshot\": " + json_str(painted) + "}, {\"rules-learn\": true}, {\"wait\": \"rules\"}, {\"expect\": {\"status\": \"find\"}}, "
                                     "{\"set\": {\"name\": \"rules-k\", \"value\": 4}}, {\"rules-save\": " + json_str(rules) + "}, {\"expect\": {\"error\": false}}, "
                                     "{\"screenshot\": " + json_str(enhanced) + "}, {\"rules-load\": " + json_str(rules) + "}, {\"wait\": \"rules\"}, {\"expect\": {\"status\": \"find\"}}]");
    ASSERT_EQ(run.code, 0) << run.err;
    const Shot sp = read_shot(plain), sq = read_shot(painted), se = read_shot(enhanced);
    // The brush tints the axial slice red where it painted: the click at its centre, on slice 16.
    std::size_t red = 0;
    for (std::uint32_t y = view_h; y < 700; ++y)
        for (std::uint32_t x = kPanel; x < kPanel + (1000 - kPanel) / 3; ++x) {
            const std::uint8_t* p = sq.rgba.data() + (std::size_t{y} * 1000 + x) * 4;
            red += p[0] > p[1] + 60 && p[0] > p[2] + 60;
        }
    EXPECT_GT(red, 50u) << "no painted target on the axial slice";
    EXPECT_GT(se.diff(sp, kPanel, 0, 1000, view_h), 1.0) << "the enhancement did not change the 3-D view";
    const RuleTemplate saved = load_rule_template(rules);
    EXPECT_FALSE(saved.rules.empty());
    EXPECT_GT(saved.fitness, 1.5);
    expect_like_golden(enhanced, "phantom_rules_enhanced.png");
}

TEST(Viewer, ShowsFixationsOverTheStimulusWithTheAoisAndQ) {
    VISTF_REQUIRE_XVFB();
    const auto osie = shared_attention("osie");
    VISTF_REQUIRE_SHARED(osie / "1001.jpg");
    const auto dir = scratch_dir();
    const auto aoi = dir / "aoi.json";
    std::ofstream(aoi) << R"({"aois": [{"name": "centre", "importance": 1, "circle": [400, 300, 120]}]})";
    const auto shot = dir / "shot.png";
    const std::string fix = json_str(osie / "osie_fixations_1001-1011.csv");
    // First without an image or a volume (an error in the window), then on 1001.jpg.
    const auto r = run_viewer(dir, "[{\"panel\": \"attention\"}, {\"attention\": {\"fixations\": [" + fix + "]}}, {\"expect\": {\"error\": true}}, "
                                   "{\"attention\": {\"fixations\": [" + fix + "], \"image\": " + json_str(osie / "1001.jpg") + ", \"aoi\": " + json_str(aoi) + "}}, "
                                   "{\"expect\": {\"error\": false}}, {\"expect\": {\"status\": \"centre\"}}, {\"expect\": {\"status\": \"141 fixations, 15 participants\"}}, "
                                   "{\"screenshot\": " + json_str(shot) + "}]",
                            "--size 1000x700 --frame-log " + (dir / "frames.json").string());
    ASSERT_EQ(r.code, 0) << r.err;
    // The analysis ran as a job beside the window: it started in one frame and its result was
    // taken in a later one (on the window thread it would be neither).
    std::optional<std::size_t> started, ended;
    const auto frames = read_json(dir / "frames.json").at("frames");
    for (std::size_t i = 0; i < frames.size(); ++i) {
        for (const auto& j : frames[i].at("started"))
            if (j == "attention" && !started) started = i;
        for (const auto& j : frames[i].at("ended"))
            if (j == "attention" && !ended) ended = i;
    }
    ASSERT_TRUE(started && ended) << "no attention job in the frame log";
    EXPECT_GT(*ended, *started);
    const Shot s = read_shot(shot);
    // The 3-D view's place shows the photograph with the map over it: hot (red) where people
    // looked, and the AOI's white outline.
    std::size_t hot = 0, white = 0;
    for (std::uint32_t y = 0; y < s.height; ++y)
        for (std::uint32_t x = kPanel; x < s.width; ++x) {
            const std::uint8_t* p = s.rgba.data() + (std::size_t{y} * s.width + x) * 4;
            hot += p[0] > 180 && p[2] < 90 && p[1] < 120;
            white += p[0] == 255 && p[1] == 255 && p[2] == 255;
        }
    EXPECT_GT(s.lit(kPanel, 0, 1000, 700), 0.5) << "the stimulus is not shown";
    EXPECT_GT(hot, 200u) << "no fixation hot spot";
    EXPECT_GT(white, 300u) << "no AOI outline";
}

// The panels' pictures are drawn inside ImGui's frame, in its order: what ImGui draws after
// the TF canvas (here the tooltip under the pointer, saying what it is over) covers it. When
// the pictures were copied over the finished UI, the canvas hid it.
TEST(Viewer, WhatImGuiDrawsOverAPanelPictureIsSeen) {
    VISTF_REQUIRE_XVFB();
    const auto dir = scratch_dir();
    const std::string setup = "[{\"open\": " + json_str(corpus("good/le.nii")) + "}, {\"panel\": \"tf\"}, {\"tf-curve\": true}, {\"frames\": 3}";
    const auto first = run_viewer(dir, setup + "]", "--size 1000x700 --frame-log " + (dir / "frames.json").string());
    ASSERT_EQ(first.code, 0) << first.err;
    const auto canvas = read_json(dir / "frames.json").at("tf_canvas").get<std::array<int, 4>>();
    ASSERT_GT(canvas[2], 50);
    ASSERT_GT(canvas[3], 50);
    const int cx = canvas[0] + canvas[2] / 3, cy = canvas[1] + canvas[3] / 3;
    const auto plain = dir / "plain.png", hovered = dir / "hovered.png";
    const auto r = run_viewer(dir, setup + ", {\"screenshot\": " + json_str(plain) + "}, {\"hover\": [" + std::to_string(cx) + ", " + std::to_string(cy) +
                                       "]}, {\"frames\": 3}, {\"screenshot\": " + json_str(hovered) + "}]",
                              "--size 1000x700");
    ASSERT_EQ(r.code, 0) << r.err;
    const Shot a = read_shot(plain), b = read_shot(hovered);
    const auto x0 = static_cast<std::uint32_t>(canvas[0]), y0 = static_cast<std::uint32_t>(canvas[1]);
    EXPECT_GT(b.diff(a, x0, y0, x0 + static_cast<std::uint32_t>(canvas[2]), y0 + static_cast<std::uint32_t>(canvas[3])), 0.5)
        << "the tooltip over the TF canvas is hidden by the canvas";
}

// As `vistf render --tf ct-bone` warns on data that do not read as HU, so does the viewer:
// on stderr and in the status line, naming the presets that suit the volume.
TEST(Viewer, ACtPresetOnDataThatAreNotHuIsWarnedOf) {
    VISTF_REQUIRE_XVFB();
    const auto dir = scratch_dir();
    const auto r = run_viewer(dir, "[{\"open\": " + json_str(corpus("good/le.nii")) + "}, {\"tf\": \"ct-bone\"}, "
                                   "{\"expect\": {\"status\": \"warning\"}}, {\"expect\": {\"status\": \"mr-\"}}, {\"tf\": \"mr-head\"}, "
                                   "{\"expect\": {\"status\": \"transfer function: mr-head\"}}, {\"close\": true}]");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("vistf-viewer: warning:"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("warning", r.err.find("mr-head")), std::string::npos) << "mr-head suits it: no warning\n" << r.err;
}

TEST(Viewer, ABadFileIsReportedInTheWindowAndTheViewerCarriesOn) {
    VISTF_REQUIRE_XVFB();
    const auto dir = scratch_dir();
    const auto shot = dir / "shot.png";
    const auto bad = corpus("bad/empty.nii");
    const auto r = run_viewer(dir, "[{\"open\": " + json_str(bad) + "}, {\"expect\": {\"error\": true}}, {\"expect\": {\"status\": \"empty.nii\"}}, "
                                   "{\"open\": " + json_str(dir / "missing.nii") + "}, {\"expect\": {\"status\": \"missing.nii\"}}, {\"tf\": \"no-such-preset\"}, "
                                   "{\"expect\": {\"error\": true}}, {\"screenshot\": " + json_str(shot) + "}]");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("empty.nii"), std::string::npos) << r.err;
    EXPECT_TRUE(std::filesystem::exists(shot));
}

TEST(Viewer, ResizingRecreatesTheSwapchainAndClosingCancelsWork) {
    VISTF_REQUIRE_XVFB();
    const auto vol = shared_data("sim/neghip.slc");
    VISTF_REQUIRE_SHARED(vol);
    const auto dir = scratch_dir();
    const auto small = dir / "small.png", big = dir / "big.png";
    const auto r = run_viewer(dir, "[{\"open\": " + json_str(vol) + "}, {\"resize\": [800, 600]}, {\"screenshot\": " + json_str(small) + "}, {\"resize\": [1200, 800]}, "
                                   "{\"screenshot\": " + json_str(big) + "}, {\"set\": {\"name\": \"iterations\", \"value\": 50}}, {\"run\": \"auto-tf\"}, "
                                   "{\"frames\": 2}, {\"close\": true}]");
    ASSERT_EQ(r.code, 0) << r.err;
    // 50 Newton iterations take far longer than two frames: the close must have cut them off
    // (were cancelling broken, the job would run to its end and the exit code still be 0).
    EXPECT_NE(r.err.find("vistf-viewer: closing: auto TF cancelled"), std::string::npos) << r.err;
    const Shot s = read_shot(small), b = read_shot(big);
    EXPECT_EQ(s.width, 800u);
    EXPECT_EQ(s.height, 600u);
    EXPECT_EQ(b.width, 1200u);
    EXPECT_EQ(b.height, 800u);
    EXPECT_GT(b.lit(kPanel, 0, 1200, 500), 0.05);
}

// --screenshot alone (no --script) writes the window once drawn in full, then exits: with a
// volume and with none. It used to wait for input forever once the shot was taken. The frame
// log shows one present semaphore per swapchain image (the semaphore-reuse hazard).
TEST(Viewer, ScreenshotWithoutAScriptWritesTheShotAndExits) {
    VISTF_REQUIRE_XVFB();
    const auto vol = shared_data("sim/neghip.slc");
    VISTF_REQUIRE_SHARED(vol);
    const auto dir = scratch_dir();
    const std::string viewer = "timeout 120 " + xvfb_run() + " -s '-screen 0 1600x1000x24' '" + std::string(VISTF_VIEWER) + "' --size 800x600 ";
    const auto shot = dir / "shot.png", empty = dir / "empty.png", log = dir / "frames.json";
    const auto r = run_command(dir, "VISTF_VALIDATION=1 " + viewer + "'" + vol.string() + "' --screenshot '" + shot.string() + "' --frame-log '" + log.string() + "'");
    ASSERT_EQ(r.code, 0) << "124 is the timeout: " << r.err;
    const Shot s = read_shot(shot);
    EXPECT_EQ(s.width, 800u);
    EXPECT_GT(s.lit(kPanel, 0, 800, 400), 0.05) << "the 3-D view shows no volume";
    // A structural check (Debian 12's validation layers do not flag the reuse hazard): the
    // presenter keeps a present semaphore for each swapchain image.
    const auto frames = nlohmann::json::parse(slurp(log));
    EXPECT_GE(frames.at("swapchain_images").get<int>(), 2);
    EXPECT_EQ(frames.at("present_semaphores"), frames.at("swapchain_images"));
    const auto none = run_command(dir, viewer + "--screenshot '" + empty.string() + "'");
    ASSERT_EQ(none.code, 0) << "124 is the timeout: " << none.err;
    EXPECT_TRUE(std::filesystem::exists(empty));
}

// A weight edit of session A still running when session B (on the same volume) is opened
// must not end up in B's file: results carry the session they belong to.
TEST(Viewer, AnEditOfOneSessionIsNeverSavedIntoAnother) {
    VISTF_REQUIRE_XVFB();
    const auto vol = shared_data("sim/neghip.slc");
    VISTF_REQUIRE_SHARED(vol);
    const auto dir = scratch_dir();
    const auto a = dir / "a.json", b = dir / "b.json";
    for (const auto& [session, k] : {std::pair{a, 5}, std::pair{b, 4}}) {
        const auto made = run_vistf("--quiet cluster '" + vol.string() + "' -o '" + session.string() + "' --som 16 --clusters " + std::to_string(k) + " --sample 0.2");
        ASSERT_EQ(made.code, 0) << made.err;
    }
    const std::string b_before = slurp(b);
    const auto r = run_viewer(dir, "[{\"open\": " + json_str(a) + "}, {\"cluster-weight\": {\"cluster\": 1, \"weight\": 3}}, {\"open\": " + json_str(b) + "}, "
                                   "{\"wait\": \"clusters\"}, {\"frames\": 3}, {\"expect\": {\"status\": \"4 clusters\"}}]");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(load_session(b).centres.k, 4) << "A's clusters were saved into B's file";
    EXPECT_EQ(slurp(b), b_before) << "B's file was rewritten";
    // Opening A again reads it afresh: the edit of the earlier opening is stale too.
    const std::string a_before = slurp(a);
    const auto again = run_viewer(dir, "[{\"open\": " + json_str(a) + "}, {\"cluster-weight\": {\"cluster\": 1, \"weight\": 3}}, {\"open\": " + json_str(a) + "}, "
                                       "{\"wait\": \"clusters\"}, {\"frames\": 3}, {\"expect\": {\"status\": \"5 clusters\"}}]");
    ASSERT_EQ(again.code, 0) << again.err;
    EXPECT_EQ(slurp(a), a_before) << "the stale edit was written back";
}

// The clusters' labels change under the 3-D view while auto TF runs on its worker: the job's
// TF must be the one the same run designs on the volume alone (lavapipe computes the same each
// run), whatever the view shows meanwhile. The old race was on memory (the view reassigned the
// labels the worker was uploading) and did not change this TF: ASan here, in CI, and
// scripts/tsan_viewer.sh under ThreadSanitizer (which reports it on the old code) catch that.
TEST(Viewer, TogglingClustersWhileAutoTfRunsLeavesTheJobAlone) {
    VISTF_REQUIRE_XVFB();
    const auto vol = shared_data("sim/neghip.slc");
    VISTF_REQUIRE_SHARED(vol);
    const auto dir = scratch_dir();
    const auto session = dir / "s.json", calm = dir / "calm.json", busy = dir / "busy.json";
    const auto made = run_vistf("--quiet cluster '" + vol.string() + "' -o '" + session.string() + "' --som 16 --clusters 5 --sample 0.2");
    ASSERT_EQ(made.code, 0) << made.err;
    // The same auto TF on the volume alone, and on the session's volume with its clusters shown
    // (all but cluster 2) and toggled while the job runs.
    const auto script = [&](const std::string& before, const std::string& during, const std::filesystem::path& tf) {
        return "[" + before + "{\"set\": {\"name\": \"iterations\", \"value\": 4}}, {\"run\": \"auto-tf\"}, " + during +
               "{\"wait\": \"auto-tf\"}, {\"expect\": {\"status\": \"auto TF done\"}}, {\"save-tf\": " + json_str(tf) + "}]";
    };
    std::string toggles;
    for (int i = 0; i < 12; ++i)
        toggles += "{\"cluster-toggle\": " + std::to_string(1 + i % 5) + "}, {\"set\": {\"name\": \"show-clusters\", \"value\": " + (i % 3 ? "true" : "false") + "}}, ";
    const auto quiet = run_viewer(dir, script("{\"open\": " + json_str(vol) + "}, ", "", calm));
    ASSERT_EQ(quiet.code, 0) << quiet.err;
    const auto r = run_viewer(dir, script("{\"open\": " + json_str(session) + "}, {\"cluster-toggle\": 2}, ", toggles, busy));
    ASSERT_EQ(r.code, 0) << r.err;
    const TransferFunction a = load_transfer_function(calm), b = load_transfer_function(busy);
    ASSERT_FALSE(a.rgba.empty());
    EXPECT_EQ(a.rgba, b.rgba) << "the labels shown during the job changed the TF it designed";
}

TEST(Viewer, AScriptWithATypoFailsBeforeAnyWindowOpens) {
    const auto dir = scratch_dir();
    const auto path = dir / "s.json";
    std::ofstream(path) << R"([{"open": "x.nii"}, {"screenshoot": "a.png"}])";
    // No Xvfb: the script is checked before the window is opened.
    const auto r = run_command(dir, "DISPLAY= '" + std::string(VISTF_VIEWER) + "' --script '" + path.string() + "'");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("action 2: unknown action \"screenshoot\""), std::string::npos) << r.err;
}

}  // namespace
}  // namespace vistf::test
