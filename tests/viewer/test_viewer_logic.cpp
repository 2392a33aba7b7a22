// The viewer's logic without a window: script checking, camera gestures and the TF editor.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "engine/render/camera.hpp"
#include "engine/util/errors.hpp"
#include "ui/viewer/attention_view.hpp"
#include "ui/viewer/camera_control.hpp"
#include "ui/viewer/cluster_view.hpp"
#include "ui/viewer/jobs.hpp"
#include "ui/viewer/rules_view.hpp"
#include "ui/viewer/script.hpp"
#include "tests/viewer/script_error.hpp"
#include "ui/viewer/script_requests.hpp"
#include "ui/viewer/setting_ranges.hpp"
#include "ui/viewer/slice_fit.hpp"
#include "ui/viewer/tf_editor.hpp"

namespace vistf::viewer {
namespace {


TEST(ViewerScript, ParsesEveryKindOfAction) {
    const auto actions = parse_script(R"([{"open": "a.nii"}, {"tf": "ct-bone"}, {"camera": {"azimuth": 10, "view": "+x", "zoom": 2}},
        {"drag": {"dx": 5, "dy": -3, "button": "middle"}}, {"scroll": 1}, {"panel": "auto-tf"}, {"set": {"name": "window", "value": 40}},
        {"run": "auto-tf"}, {"wait": "auto-tf"}, {"frames": 3}, {"resize": [640, 480]}, {"screenshot": "a.png"},
        {"expect": {"status": "opened"}}, {"save-tf": "t.json"}, {"cancel": "auto-tf"}, {"close": true}])",
                                      "s.json");
    ASSERT_EQ(actions.size(), 16u);
    EXPECT_EQ(actions[2].kind, "camera");
    EXPECT_EQ(actions[2].where, "s.json: action 3");
}

TEST(ViewerScript, NamesTheActionThatIsWrong) {
    EXPECT_NE(script_error(R"([{"open": "a"}, {"opne": "b"}])").find("s.json: action 2: unknown action \"opne\""), std::string::npos);
    EXPECT_NE(script_error(R"([{"set": {"name": "windw", "value": 1}}])").find("unknown setting \"windw\""), std::string::npos);
    EXPECT_NE(script_error(R"([{"panel": "nope"}])").find("\"panel\" is one of file"), std::string::npos);
    EXPECT_NE(script_error(R"([{"frames": 0}])").find("1..100000"), std::string::npos);
    EXPECT_NE(script_error(R"([{"screenshot": "a.jpg"}])").find(".png"), std::string::npos);
    EXPECT_NE(script_error(R"([{"camera": {"azimut": 3}}])").find("unknown camera field \"azimut\""), std::string::npos);
    EXPECT_NE(script_error(R"([{"tf-drag": {"from": [0.5, 0.5], "to": [1.5, 0.5]}}])").find("each in [0, 1]"), std::string::npos);
    EXPECT_NE(script_error(R"([{"tf-widget": {"shape": "blob", "centre": [0.5, 0.5], "half_size": [0.1, 0.1], "rgba": [1, 1, 1, 1]}}])")
                  .find("action 1: widget 0: \"shape\""),
              std::string::npos);
    EXPECT_NE(script_error(R"([{"open": "a", "tf": "b"}])").find("one key"), std::string::npos);
    EXPECT_NE(script_error(R"({"open": "a"})").find("JSON array"), std::string::npos);
    EXPECT_NE(script_error(R"([{"open": )").find("not valid JSON"), std::string::npos);
    EXPECT_NE(script_error(R"([{"drag": {"dx": 1}}])").find("\"drag\" takes"), std::string::npos);
}

// The script accepts exactly the values the panels' sliders offer (one table for both): the
// ends of each range pass, just past them fails with the range in the message.
TEST(ViewerScript, SettingsTakeTheRangesThePanelsOffer) {
    const auto& names = setting_names();
    const std::map<std::string, std::string> in_action{{"elevation", R"([{"camera": {"elevation": V}}])"},
                                                       {"zoom", R"([{"camera": {"zoom": V}}])"},
                                                       {"cluster-weight", R"([{"cluster-weight": {"cluster": 1, "weight": V}}])"},
                                                       {"cutoff", R"([{"attention": {"fixations": ["f.csv"], "cutoff": V}}])"},
                                                       {"rules-brush", R"([{"rules-paint": {"slice": 0, "at": [1, 1], "radius": V}}])"},
                                                       {"clusters", R"([{"cluster": {"clusters": V}}])"},
                                                       {"som", R"([{"cluster": {"som": V}}])"},
                                                       {"epochs", R"([{"cluster": {"epochs": V}}])"},
                                                       {"sample", R"([{"cluster": {"sample": V}}])"},
                                                       {"cluster-seed", R"([{"cluster": {"seed": V}}])"},
                                                       {"size-floor", R"([{"cluster": {"size-floor": V}}])"},
                                                       {"overview-alpha", R"([{"cluster": {"alpha": V}}])"},
                                                       {"overview-beta", R"([{"cluster": {"beta": V}}])"}};
    for (const SettingRange& r : kSettingRanges) {
        const std::string name(r.name);
        std::vector<std::string> scripts;
        if (std::find(names.begin(), names.end(), name) != names.end()) scripts.push_back(R"([{"set": {"name": ")" + name + R"(", "value": V}}])");
        if (in_action.contains(name)) scripts.push_back(in_action.at(name));
        ASSERT_FALSE(scripts.empty()) << name << " is neither a setting nor an action's field";
        const auto with = [](std::string s, double v) {
            std::ostringstream o;
            o.precision(17);  // the ends exactly
            o << v;
            return s.replace(s.find('V'), 1, o.str());
        };
        for (const auto& script : scripts) {
            EXPECT_EQ(script_error(with(script, r.min)), "") << with(script, r.min);
            EXPECT_EQ(script_error(with(script, r.max)), "") << with(script, r.max);
            for (const double past : {r.max + std::max(1.0, std::abs(r.max)), r.min - std::max(1.0, std::abs(r.min))})
                EXPECT_NE(script_error(with(script, past)).find("takes a number in"), std::string::npos) << name << ": " << with(script, past);
        }
    }
    EXPECT_NE(script_error(R"([{"set": {"name": "rules-k", "value": 50}}])").find("\"rules-k\" takes a number in 0..10"), std::string::npos);
    EXPECT_NE(script_error(R"([{"set": {"name": "rules-brush", "value": 100}}])").find("0.5..30"), std::string::npos);
}

// A job's result carries what it was started for: taken while that is still open, dropped
// (and the reason said) once another volume, session or TF replaced it. Parts a job does not
// read never make it stale.
TEST(ViewerJobs, AResultIsTakenOnlyWhileWhatItBelongsToIsOpen) {
    auto finished = [](auto& job) {
        while (!job.finished()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    };
    const JobOwner started{1, 4, 2};
    Job<int> job("count", {1, std::nullopt, 2}, [](const Progress&, JobLog& log) {
        log.post(0.5);
        log.post(0.25);
        return 7;
    });
    finished(job);
    EXPECT_EQ(job.log(), (std::vector<double>{0.5, 0.25}));
    std::optional<std::string> stale;
    EXPECT_FALSE(job.take_result_for({2, 4, 2}, stale));
    ASSERT_TRUE(stale);
    EXPECT_EQ(*stale, "another volume was opened while it ran");
    EXPECT_FALSE(job.take_result()) << "a dropped result is gone";

    Job<int, std::string> edit("cluster edit", {1, std::nullopt, 2}, [](const Progress&, JobLog&) { return 3; }, "cluster 2 at weight 1.5");
    finished(edit);
    EXPECT_EQ(edit.request(), "cluster 2 at weight 1.5");
    EXPECT_FALSE(edit.take_result_for({1, 4, 3}, stale));
    EXPECT_EQ(stale.value_or(""), "another clustering session was opened while it ran");
    Job<int> fresh("rules", {1, std::nullopt, std::nullopt}, [](const Progress&, JobLog&) { return 5; });
    finished(fresh);
    EXPECT_EQ(fresh.take_result_for({1, 9, 9}, stale), 5) << "a TF or session it does not read changed";
    EXPECT_FALSE(stale);
    EXPECT_EQ(JobOwner({1, 4, std::nullopt}).stale_against(started), std::nullopt);
    EXPECT_EQ(JobOwner({1, 3, std::nullopt}).stale_against(started).value_or(""), "the TF was changed while it ran");

    // What threw is the error, and no result comes back.
    Job<int> failing("auto TF", {}, [](const Progress&, JobLog&) -> int { throw InputError("x.nii: truncated"); });
    finished(failing);
    EXPECT_EQ(failing.error(), "x.nii: truncated");
    EXPECT_FALSE(failing.take_result_for(started, stale));
    EXPECT_FALSE(stale);
    // Cancelling ends the work at its next check.
    Job<int> long_one("comparison", {}, [](const Progress& p, JobLog&) {
        for (;;) {
            p.throw_if_cancelled("waiting");
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        return 0;
    });
    EXPECT_TRUE(status_of(&long_one).running);
    long_one.stop();
    EXPECT_EQ(long_one.error(), "cancelled");
    EXPECT_FALSE(status_of(&long_one).running);
}

// A script action asks what the panel's widget asks: the same state edit and the same Request,
// so App::handle is the one dispatcher. Pacing and mouse actions are not requests.
TEST(ViewerScript, EachActionBecomesThePanelsRequests) {
    const auto actions = parse_script(R"([{"open": "a.nii"}, {"tf": "ct-bone"}, {"camera": {"view": "+y", "zoom": 2}},
        {"set": {"name": "rules-k", "value": 2.5}}, {"set": {"name": "window", "value": 40}}, {"cluster-weight": {"cluster": 3, "weight": 1.5}},
        {"rules-learn": true}, {"export-tf": {"format": "vtk", "path": "t.vti"}}, {"cancel": "export"}, {"run": "compare"},
        {"attention": {"fixations": ["f.asc"], "cutoff": 4}}, {"set": {"name": "progressive", "value": true}}, {"wait": "render"},
        {"drag": {"dx": 5, "dy": 0}}, {"cluster-toggle": 2}, {"use-variant": "gmag"}])",
                                      "s.json");
    ViewerState state;
    const ScriptContext context{true, false};
    auto request = [&](std::size_t i) { return requests_for(actions[i], state, context); };
    EXPECT_EQ(request(0)->open, "a.nii");
    EXPECT_EQ(request(1)->load_tf, "ct-bone");
    EXPECT_TRUE(request(2)->view_changed);
    EXPECT_EQ(state.camera.axis_view, "+y");
    EXPECT_DOUBLE_EQ(state.camera.zoom, 2);
    const auto k = request(3);
    EXPECT_TRUE(k->rules_changed);
    EXPECT_DOUBLE_EQ(state.rules.k, 2.5);
    EXPECT_TRUE(state.rules.active);
    state.rules.active = false;
    const auto surroundings = requests_for(parse_script(R"([{"set": {"name": "rules-context", "value": 0.5}}])", "c.json")[0], state, {});
    EXPECT_TRUE(surroundings->rules_changed);
    EXPECT_TRUE(state.rules.active) << "the surroundings slider switches the enhancement on; so does the script";
    // Every ranged setting asks, from a script, what the table says its slider asks.
    for (const SettingRange& range : kSettingRanges) {
        const auto& names = setting_names();
        if (std::find(names.begin(), names.end(), std::string(range.name)) == names.end()) continue;  // a field of another action
        const auto set = parse_script("[{\"set\": {\"name\": \"" + std::string(range.name) + "\", \"value\": " + nlohmann::json(range.min).dump() + "}}]", "t.json");
        ViewerState scratch;
        const auto asked = requests_for(set[0], scratch, {});
        ASSERT_TRUE(asked) << range.name;
        Requests expected;
        expected.changed(range.effect);
        EXPECT_EQ(asked->view_changed, expected.view_changed) << range.name;
        EXPECT_EQ(asked->rules_changed, expected.rules_changed) << range.name;
        EXPECT_EQ(asked->clusters_changed, expected.clusters_changed) << range.name;
    }
    EXPECT_TRUE(request(4)->slices_changed);
    EXPECT_DOUBLE_EQ(state.window, 40);
    const auto weight = request(5);
    ASSERT_TRUE(weight->cluster_weight);
    EXPECT_EQ(weight->cluster_weight->cluster, 2) << "the script's ids are 1-based, the request's 0-based";
    EXPECT_FLOAT_EQ(weight->cluster_weight->weight, 1.5f);
    EXPECT_TRUE(request(6)->learn_rules);
    const auto exported = request(7);
    ASSERT_TRUE(exported->export_tf);
    EXPECT_EQ(exported->export_tf->format, TfExportFormat::vtk);
    EXPECT_EQ(exported->export_tf->path, "t.vti");
    EXPECT_EQ(state.tf_export.path, "t.vti") << "the panel's field shows what the script exported to";
    EXPECT_TRUE(request(8)->cancel_export);
    EXPECT_TRUE(request(9)->run_comparison);
    EXPECT_TRUE(request(10)->run_attention);
    EXPECT_EQ(state.attention.fixation_files, std::vector<std::string>{"f.asc"});
    EXPECT_DOUBLE_EQ(state.attention.cutoff, 4);
    for (std::size_t i : {11u, 12u, 13u}) EXPECT_FALSE(request(i)) << actions[i].kind << " is the script runner's";
    EXPECT_THROW(request(14), UsageError) << "no clustering session is open";
    EXPECT_THROW(request(15), UsageError) << "no comparison has finished";
    // A rename while a weight edit runs would be written over by the edit's copy of the session.
    ViewerState with_session;
    with_session.clusters.session = ClusterSession{};
    with_session.clusters.session->structures.push_back({});
    with_session.clusters.session->structures.back().name = "bone";
    const auto rename = parse_script(R"([{"cluster-rename": {"from": "bone", "to": "skull"}}])", "r.json");
    EXPECT_THROW(requests_for(rename[0], with_session, {true, false, true}), UsageError);
    EXPECT_EQ(with_session.clusters.session->structures[0].name, "bone") << "refused before any edit";
    EXPECT_TRUE(requests_for(rename[0], with_session, {true, false, false})->structures_edited);
    EXPECT_EQ(with_session.clusters.session->structures[0].name, "skull");
}

TEST(ViewerCamera, DraggingRightTurnsTheAzimuthAndElevationStopsShortOfThePoles) {
    CameraSpec c;
    c.azimuth_deg = 30;
    c.elevation_deg = 20;
    orbit(c, 100, 0);
    EXPECT_NEAR(c.azimuth_deg, 30 - 100 * kOrbitDegreesPerPixel, 1e-9);
    orbit(c, 0, 10000);
    EXPECT_DOUBLE_EQ(c.elevation_deg, 87);
    for (const double dx : {2000.0, -5000.0, 450.0}) {  // wraps into [-180, 180)
        orbit(c, dx, 0);
        EXPECT_GE(c.azimuth_deg, -180) << dx;
        EXPECT_LT(c.azimuth_deg, 180) << dx;
    }
}

TEST(ViewerCamera, OrbitFromAnAxisViewStartsWhereThatViewLooks) {
    const Vec3 extent{100, 120, 80};
    for (const char* v : {"+x", "-x", "+y", "-y"}) {
        CameraSpec axis;
        axis.axis_view = v;
        const Camera a = make_camera(axis, extent), b = make_camera(orbit_equivalent(axis), extent);
        for (int k = 0; k < 3; ++k) {
            EXPECT_NEAR(a.forward[k], b.forward[k], 1e-9) << v;
            EXPECT_NEAR(a.up[k], b.up[k], 1e-9) << v;
        }
    }
    CameraSpec top;
    top.axis_view = "+z";
    const Camera a = make_camera(top, extent), b = make_camera(orbit_equivalent(top), extent);
    EXPECT_GT(a.forward[0] * b.forward[0] + a.forward[1] * b.forward[1] + a.forward[2] * b.forward[2], std::cos(4 * M_PI / 180));
}

TEST(ViewerCamera, ZoomNarrowsTheImageAndPanMovesTheEyeSideways) {
    const Vec3 extent{100, 100, 100};
    CameraSpec c;
    const Camera before = make_camera(c, extent);
    zoom(c, 3);
    EXPECT_NEAR(c.zoom, std::pow(1.15, 3), 1e-12);
    EXPECT_NEAR(make_camera(c, extent).half_extent, before.half_extent / c.zoom, 1e-12);
    zoom(c, 1000);
    EXPECT_DOUBLE_EQ(c.zoom, 50);
    CameraSpec p;
    pan(p, 100, 0, 500);  // dragging right moves the volume right: the eye goes left
    const Camera moved = make_camera(p, extent);
    double along_right = 0;
    for (int k = 0; k < 3; ++k) along_right += (moved.eye[k] - before.eye[k]) * before.right[k];
    EXPECT_LT(along_right, 0);
    EXPECT_NEAR(moved.forward[0], before.forward[0], 1e-12);  // the direction of view is kept
}

}  // namespace
}  // namespace vistf::viewer

namespace vistf::viewer {
namespace {

TfWidget gauss(double x, double y) { return {TfWidget::Shape::gaussian, {x, y}, {0.05, 0.1}, {1.0f, 0.5f, 0.2f, 0.8f}}; }

TEST(ViewerTfEditor, DragsMoveWidgetsAndTheirCornerResizesThem) {
    TfEditor e;
    start_widgets(e);
    add_widget(e, gauss(0.3, 0.4));
    add_widget(e, {TfWidget::Shape::rectangle, {0.7, 0.5}, {0.1, 0.2}, {0.2f, 0.4f, 1.0f, 0.5f}});
    EXPECT_EQ(pick(e, 0.3, 0.45), 0);
    EXPECT_EQ(pick(e, 0.75, 0.6), 1);
    EXPECT_EQ(pick(e, 0.5, 0.95), -1);
    ASSERT_TRUE(drag(e, 0.3, 0.4, 0.35, 0.5));  // picks the Gaussian and moves it
    EXPECT_EQ(e.selected, 0);
    EXPECT_NEAR(e.widgets[0].centre[0], 0.35, 1e-12);
    EXPECT_NEAR(e.widgets[0].centre[1], 0.5, 1e-12);
    // Its upper-right corner (two sigma out) resizes it.
    ASSERT_TRUE(drag(e, 0.45, 0.7, 0.55, 0.9));
    EXPECT_NEAR(e.widgets[0].half_size[0], 0.1, 1e-12);
    EXPECT_NEAR(e.widgets[0].half_size[1], 0.2, 1e-12);
    EXPECT_FALSE(drag(e, 0.02, 0.98, 0.1, 0.9)) << "a drag on empty canvas changes nothing";
    EXPECT_TRUE(drag(e, 0.7, 0.5, 1.5, -2.0));
    EXPECT_EQ(e.widgets[1].centre, (std::array<double, 2>{1.0, 0.0})) << "centres stay on the canvas";
    click(e, 0.02, 0.98);
    EXPECT_EQ(e.selected, -1);
    click(e, 0.35, 0.5);
    remove_selected(e);
    ASSERT_EQ(e.widgets.size(), 1u);
    EXPECT_EQ(e.widgets[0].shape, TfWidget::Shape::rectangle);
}

TEST(ViewerTfEditor, TheEditedTfKeepsTheDomainsAndReopensAsWidgets) {
    TfEditor e;
    add_widget(e, gauss(0.5, 0.5));
    TransferFunction current;
    current.intensity_domain = std::array<double, 2>{-1000, 3000};
    current.gradient_max = 250;
    const TransferFunction tf = edited_tf(e, current);
    EXPECT_TRUE(tf.is_2d());
    EXPECT_EQ(tf.intensity_domain, current.intensity_domain);
    EXPECT_EQ(tf.gradient_max, current.gradient_max);
    EXPECT_GT(tf.at(128, 32)[3], 0.7f);
    EXPECT_EQ(tf.at(0, 0)[3], 0.0f);
    TfEditor again;
    begin_editing(again, parse_transfer_function(to_json(tf), "saved"));
    ASSERT_EQ(again.mode, TfEditor::Mode::widgets);
    ASSERT_EQ(again.widgets.size(), 1u);
    EXPECT_EQ(again.widgets[0].centre, e.widgets[0].centre);
    TfEditor bins_only;
    TransferFunction plain = tf;
    plain.widgets = nullptr;
    begin_editing(bins_only, plain);
    EXPECT_EQ(bins_only.mode, TfEditor::Mode::none);
    EXPECT_EQ(edited_tf(bins_only, plain).rgba, plain.rgba);
}

TEST(ViewerTfEditor, TheCurveTakesNewPointsAndKeepsItsEnds) {
    TfEditor e;
    start_curve(e);
    const std::size_t n = e.curve.size();
    click(e, 0.25, 0.6);  // beside the curve: a new point
    ASSERT_EQ(e.curve.size(), n + 1);
    EXPECT_EQ(e.curve[static_cast<std::size_t>(e.selected)].x, 0.25);
    EXPECT_FLOAT_EQ(e.curve[static_cast<std::size_t>(e.selected)].rgba[3], 0.6f);
    ASSERT_TRUE(drag(e, 0.25, 0.6, 0.9, 0.7));  // inner points stay between their neighbours
    EXPECT_LE(e.curve[static_cast<std::size_t>(e.selected)].x, 0.5);
    click(e, 1.0, e.curve.back().rgba[3]);
    ASSERT_TRUE(drag(e, 1.0, e.curve.back().rgba[3], 0.5, 0.1));
    EXPECT_EQ(e.curve.back().x, 1.0) << "the last point stays at the end";
    EXPECT_NEAR(e.curve.back().rgba[3], 0.1, 1e-6);
    const TransferFunction tf = edited_tf(e, {});
    EXPECT_FALSE(tf.is_2d());
    TfEditor again;
    begin_editing(again, tf);
    EXPECT_EQ(again.mode, TfEditor::Mode::curve);
    EXPECT_EQ(again.curve.size(), e.curve.size());
}

TEST(ViewerTfEditor, TheCanvasShowsTheHistogramTheTfAndTheOutlines) {
    TfEditor e;
    add_widget(e, {TfWidget::Shape::rectangle, {0.5, 0.5}, {0.2, 0.2}, {1.0f, 0.0f, 0.0f, 1.0f}});
    const TransferFunction tf = edited_tf(e, {});
    CanvasHistogram h{std::vector<float>(16 * 8, 1.0f), 16, 8};
    const Pixels p = canvas_image(e, tf, h, 100, 50);
    ASSERT_EQ(p.rgba.size(), 100u * 50 * 4);
    auto at = [&](int x, int y) { return &p.rgba[(static_cast<std::size_t>(y) * 100 + static_cast<std::size_t>(x)) * 4]; };
    EXPECT_GT(at(50, 25)[0], 200);  // inside: the TF's red
    EXPECT_LT(at(50, 25)[1], 30);
    EXPECT_EQ(at(5, 5)[0], at(5, 5)[1]) << "outside: the histogram in grey";
    EXPECT_GT(at(5, 5)[0], 100);
    EXPECT_EQ(at(69, 25)[0], 255) << "the selected widget's outline is white";
    EXPECT_EQ(at(69, 25)[1], 255);
}

}  // namespace
}  // namespace vistf::viewer

namespace vistf::viewer {
namespace {

// A 4 x 4 SOM whose quadrants belong to clusters 0, 1 (upper right), 1 (lower left), 2
// (row-major, row 0 at the top).
ClusterSession tiny_session() {
    ClusterSession s;
    s.som.size = 4;
    s.neuron_cluster = {0, 0, 1, 1, 0, 0, 1, 1, 1, 1, 2, 2, 1, 1, 2, 2};
    s.centres.k = 3;
    s.overview = {{{1, 0, 0}, 0.1f}, {{0, 1, 0}, 0.2f}, {{0, 0, 1}, 0.3f}};
    s.clusters.resize(3);
    s.structures.push_back({"vessels", {2}, {1, 1, 0}, 0.5f});
    return s;
}

TEST(ViewerClusters, ClicksOnTheSomToggleClustersAndStructuresShowTheirOwn) {
    ClusterView v;
    begin_clusters(v, tiny_session(), "s.json");
    EXPECT_TRUE(v.active);
    EXPECT_EQ(cluster_at(v, 0.25, 0.25), 0);
    EXPECT_EQ(cluster_at(v, 0.75, 0.25), 1);
    EXPECT_EQ(cluster_at(v, 0.25, 0.75), 1);
    EXPECT_EQ(cluster_at(v, 0.75, 0.75), 2);
    EXPECT_EQ(cluster_at(v, 1.2, 0.5), -1);
    toggle(v, cluster_at(v, 0.75, 0.25));
    auto styles = shown_styles(v);
    EXPECT_EQ(styles[1].opacity, 0.0f) << "a hidden cluster is drawn at opacity 0";
    EXPECT_EQ(styles[0].opacity, 0.1f);
    const Pixels som = som_picture(v, 4);  // neurons on a cluster's boundary are drawn dark
    ASSERT_EQ(som.width, 16u);
    EXPECT_EQ(som.rgba[0], 255) << "cluster 0 in its red";
    EXPECT_GT(som.rgba[(0 * 16 + 14) * 4 + 1], 20) << "hidden cluster 1 still drawn";
    EXPECT_LT(som.rgba[(0 * 16 + 14) * 4 + 1], 100) << "hidden cluster 1 dimmed";
    // Numbered (as the clusters tab shows it), the ids are written on it in white.
    auto light = [](const Pixels& p) {  // near-white: the ids' text
        std::size_t n = 0;
        for (std::size_t i = 0; i + 3 < p.rgba.size(); i += 4) n += p.rgba[i] > 180 && p.rgba[i + 1] > 180 && p.rgba[i + 2] > 180;
        return n;
    };
    EXPECT_EQ(light(som_picture(v, 32)), 0u);
    EXPECT_GT(light(som_picture(v, 32, true)), 20u) << "the cluster ids are written on the SOM";
    ASSERT_TRUE(show_structure(v, "vessels"));
    styles = shown_styles(v);
    EXPECT_EQ(styles[0].opacity, 0.0f);
    EXPECT_EQ(styles[2].rgb, (std::array<float, 3>{1, 1, 0}));
    EXPECT_EQ(styles[2].opacity, 0.5f);
    EXPECT_FALSE(show_structure(v, "nope"));
}

}  // namespace

TEST(ViewerAttention, ThePictureOutlinesEachAoiAndFitsTheViewKeepingItsAspect) {
    attention::RgbImage grey{20, 10, std::vector<float>(20 * 10 * 3, 0.5f)};
    attention::Map map(20, 10);
    map.at(5, 5) = 1;  // hot: red-brown over grey
    attention::Aoi box;
    box.shape = attention::Aoi::Shape::polygon;
    box.polygon = {{10, 2}, {16, 2}, {16, 8}, {10, 8}};
    const Pixels p = attention_picture(grey, map, {box});
    ASSERT_EQ(p.width, 20u);
    const auto px = [&](std::uint32_t x, std::uint32_t y) { return p.rgba.data() + 4 * (std::size_t{y} * p.width + x); };
    EXPECT_EQ(px(10, 2)[0], 255);  // the box's corner pixel is outline
    EXPECT_EQ(px(13, 5)[0], 128);  // its inside is the untouched stimulus
    EXPECT_EQ(px(3, 3)[0], 128);   // outside too
    EXPECT_GT(px(5, 5)[0], px(5, 5)[2]);  // the fixated pixel is warm
    // 20 x 10 into 40 x 40: scaled by 2, centred vertically on black.
    const Pixels f = fit_into(p, 40, 40);
    ASSERT_EQ(f.width, 40u);
    EXPECT_EQ(f.rgba[4 * (5 * 40 + 5)], 0);                   // the black band above
    EXPECT_EQ(f.rgba[4 * ((10 + 2 * 2) * 40 + 2 * 10)], 255);  // the corner at (10, 2), scaled
}

TEST(ViewerRules, TheBrushPaintsADiscOnItsSliceAndThePointerLandsOnTheVoxelDrawnThere) {
    RulesView v;
    begin_rules(v, {20, 10, 8});
    v.brush = 2;
    paint(v, 3, 5.0, 4.0);
    const auto at = [&](std::size_t x, std::size_t y, std::size_t z) { return v.target[x + 20 * (y + 10 * z)]; };
    EXPECT_EQ(at(5, 4, 3), 1);
    EXPECT_EQ(at(7, 4, 3), 1);  // on the rim
    EXPECT_EQ(at(7, 6, 3), 0);  // beyond it (2.83 voxels away)
    EXPECT_EQ(at(5, 4, 2), 0);  // another slice
    EXPECT_EQ(v.slices, (std::vector<std::size_t>{3}));
    v.erase = true;
    paint(v, 3, 5.0, 4.0);
    EXPECT_EQ(at(5, 4, 3), 0);
    EXPECT_THROW(painted_labels(v), UsageError);  // slice 3 is labelled but holds no target now
    v.erase = false;
    paint(v, 3, -40.0, 4.0);  // off the slice: nothing
    EXPECT_THROW(painted_labels(v), UsageError);
    paint(v, 5, 19.0, 9.0);   // the corner
    const SliceLabels l = painted_labels(v);
    EXPECT_EQ(l.axis, 2);
    EXPECT_EQ(l.slices, (std::vector<std::size_t>{3, 5}));
    EXPECT_EQ(l.target[19 + 20 * (9 + 10 * 5)], 1);
    set_axis(v, 0);
    EXPECT_TRUE(v.slices.empty());

    // An axial slice of 20 x 10 voxels of 1 mm in a 100 x 100 view: 100 x 50 pixels, centred.
    const SliceFit f = slice_fit({20, 10, 8}, {1, 1, 1}, 2, 100, 100);
    EXPECT_EQ(f.pw, 100u);
    EXPECT_EQ(f.ph, 50u);
    EXPECT_EQ(f.y0, 25u);
    EXPECT_FALSE(voxel_at(f, 50, 10));  // the black band
    for (std::uint32_t py : {0u, 17u, 49u})
        for (std::uint32_t px : {0u, 33u, 99u}) {
            const auto drawn = voxel_of_pixel(f, px, py);
            const auto under = voxel_at(f, f.x0 + px + 0.5, f.y0 + py + 0.5);
            ASSERT_TRUE(under);
            EXPECT_EQ(std::lround((*under)[0]), static_cast<long>(drawn[0]));
            EXPECT_EQ(std::lround((*under)[1]), static_cast<long>(drawn[1]));
        }
    EXPECT_EQ(voxel_of_pixel(f, 0, 0)[1], 9u);  // row 0 of the picture is the top: y up
}

}  // namespace vistf::viewer
