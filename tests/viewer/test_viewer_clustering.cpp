// The clusters tab's clustering of the open volume (issue 35): its options are `vistf
// cluster`'s with ClusterParams' defaults, the script's "cluster" action asks what the tab's
// button asks, the session lands as if opened and is written only when saved; and, under
// Xvfb, build/vistf-viewer clustering fuel from a script, with progress, cancel, a stale run
// dropped and the session saved.
#include <algorithm>
#include <fstream>
#include <chrono>
#include <set>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "compute/cluster/session.hpp"
#include "engine/io/volume_reader.hpp"
#include "engine/render/image_io.hpp"
#include "engine/util/errors.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/run_cli.hpp"
#include "tests/viewer/viewer_runner.hpp"
#include "ui/viewer/cluster_run.hpp"
#include "ui/viewer/script.hpp"
#include "tests/viewer/script_error.hpp"
#include "ui/viewer/script_requests.hpp"
#include "ui/viewer/viewer_jobs.hpp"

namespace vistf::viewer {
namespace {


TEST(ViewerClusterRun, TheTabsOptionsStartAtTheClisDefaults) {
    const ClusterRunSettings s;
    const ClusterParams cli;
    const ClusterParams p = run_params(s);
    EXPECT_EQ(p.clusters, cli.clusters);
    EXPECT_EQ(p.som.size, cli.som.size);
    EXPECT_EQ(p.som.epochs, cli.som.epochs);
    EXPECT_EQ(p.som.mode, cli.som.mode);
    EXPECT_EQ(p.sample_fraction, cli.sample_fraction);
    EXPECT_EQ(p.features.features, cli.features.features);
    EXPECT_EQ(p.seed, cli.seed);
    EXPECT_EQ(p.overview.style, cli.overview.style);
    EXPECT_EQ(p.overview.balance.importance, cli.overview.balance.importance);
    EXPECT_EQ(p.overview.balance.size_floor, cli.overview.balance.size_floor);
    EXPECT_EQ(p.overview.alpha, cli.overview.alpha);
    EXPECT_EQ(p.overview.beta, cli.overview.beta);
    const ClusterView v;
    EXPECT_EQ(v.alpha, cli.overview.alpha) << "the tab's sliders start at eq. 4.11's defaults too";
    EXPECT_EQ(v.beta, cli.overview.beta);
}

TEST(ViewerClusterRun, TheScriptsClusterActionIsCheckedWhenTheScriptIsRead) {
    EXPECT_EQ(script_error(R"([{"cluster": {"clusters": 4, "som": 8, "epochs": 3, "sample": 1, "mode": "online", "features": "int,gmag",
                                             "seed": 4000000000, "overview": "eq411", "importance": "w.json", "size-floor": 0, "alpha": 0.2,
                                             "beta": 0.05}}, {"wait": "clusters"}, {"cancel": "clusters"}, {"save-session": "s.json"}])"),
              "");
    EXPECT_NE(script_error(R"([{"cluster": {"clustres": 4}}])").find("unknown cluster field \"clustres\""), std::string::npos);
    EXPECT_NE(script_error(R"([{"cluster": {"clusters": 300}}])").find("takes a number in 1..256"), std::string::npos);
    EXPECT_NE(script_error(R"([{"cluster": {"clusters": 4.5}}])").find("takes an integer"), std::string::npos);
    EXPECT_NE(script_error(R"([{"cluster": {"som": 1}}])").find("2..1024"), std::string::npos);
    EXPECT_NE(script_error(R"([{"cluster": {"sample": 0}}])").find("cluster \"sample\""), std::string::npos);
    EXPECT_NE(script_error(R"([{"cluster": {"mode": "fast"}}])").find("batch or online"), std::string::npos);
    EXPECT_NE(script_error(R"([{"cluster": {"overview": "pretty"}}])").find("visibility or eq411"), std::string::npos);
    EXPECT_NE(script_error(R"([{"cluster": {"features": "int,colour"}}])").find("\"features\""), std::string::npos);
    EXPECT_NE(script_error(R"([{"cluster": {"alpha": 0.9}}])").find("0..0.5"), std::string::npos);
    EXPECT_NE(script_error(R"([{"cluster": 4}])").find("\"cluster\" takes"), std::string::npos);
    EXPECT_NE(script_error(R"([{"save-session": "s.png"}])").find("SESSION.json"), std::string::npos);
}

// The action sets the run section's fields as its widgets do (the others keep theirs) and asks
// what its button asks; the importance takes --importance's forms.
TEST(ViewerClusterRun, TheClusterActionSetsTheTabsFieldsAndAsksForARun) {
    const auto actions = parse_script(R"([{"cluster": {"clusters": 4, "som": 8, "sample": 1, "features": "gmag,int", "overview": "eq411"}},
        {"cluster": {"importance": "w.json", "mode": "online", "seed": 7}}, {"cluster": {"importance": "size"}}, {"cancel": "clusters"},
        {"save-session": "out/s.json"}])",
                                      "s.json");
    ViewerState state;
    const auto first = requests_for(actions[0], state, {});
    ASSERT_TRUE(first);
    EXPECT_TRUE(first->run_clustering);
    const ClusterParams& p = state.cluster_run.params;
    EXPECT_EQ(p.clusters, 4);
    EXPECT_EQ(p.som.size, 8);
    EXPECT_EQ(p.sample_fraction, 1.0);
    EXPECT_EQ(p.features.features, (std::vector<VoxelFeature>{VoxelFeature::gradient, VoxelFeature::intensity}));
    EXPECT_EQ(p.overview.style, OverviewParams::Style::eq411);
    EXPECT_EQ(p.som.epochs, ClusterParams{}.som.epochs) << "a field not given keeps the tab's value";
    EXPECT_TRUE(requests_for(actions[1], state, {})->run_clustering);
    EXPECT_EQ(p.clusters, 4) << "kept from the run before, as the tab keeps it";
    EXPECT_EQ(p.overview.balance.importance, "weights");
    EXPECT_EQ(state.cluster_run.importance_file, "w.json");
    EXPECT_EQ(p.som.mode, SomParams::Mode::online);
    EXPECT_EQ(p.seed, 7u);
    EXPECT_THROW(run_params(state.cluster_run), InputError) << "w.json does not exist: refused before any work";
    requests_for(actions[2], state, {});
    EXPECT_EQ(p.overview.balance.importance, "size");
    EXPECT_TRUE(requests_for(actions[3], state, {})->cancel_clustering);
    const auto save = requests_for(actions[4], state, {});
    EXPECT_EQ(save->save_session, "out/s.json");
    EXPECT_EQ(state.clusters.save_path, "out/s.json") << "the tab's field shows where it was saved";
}

TEST(ViewerClusterRun, AnImportanceFileIsReadWhenTheRunStarts) {
    const auto dir = test::scratch_dir();
    std::ofstream(dir / "w.json") << "[1, 2, 0, 4]";
    ClusterRunSettings s;
    s.params.overview.balance.importance = "weights";
    EXPECT_THROW(run_params(s), UsageError) << "no file given";
    s.importance_file = (dir / "w.json").string();
    const ClusterParams p = run_params(s);
    EXPECT_EQ(p.overview.balance.weights, (std::vector<double>{1, 2, 0, 4}));
    s.params.som.size = 2;
    s.params.clusters = 5;
    EXPECT_THROW(run_params(s), InvalidParameter) << "more clusters than neurons: refused before any work";
}

TEST(ViewerClusterRun, ASessionIsSavedOnlyWhereItCanBeAndNeverOverTheVolume) {
    const auto dir = test::scratch_dir();
    std::ofstream(dir / "vol.nii") << "x";
    EXPECT_NO_THROW(check_session_path(dir / "s.json", {(dir / "vol.nii").string()}));
    EXPECT_THROW(check_session_path(dir / "s.png", {}), UsageError);
    EXPECT_THROW(check_session_path(dir / ".json", {}), UsageError);
    EXPECT_THROW(check_session_path(dir / "nope" / "s.json", {}), UsageError);
    EXPECT_THROW(check_session_path("", {}), UsageError);
    std::filesystem::create_directories(dir / "d.json");
    EXPECT_THROW(check_session_path(dir / "d.json", {}), UsageError);
    std::ofstream(dir / "v.json") << "{}";
    EXPECT_THROW(check_session_path(dir / "v.json", {(dir / "v.json").string()}, (dir / "v.json").string()), UsageError)
        << "a file the viewer read is never written over";
    std::ofstream(dir / "other.json") << "{}";
    EXPECT_THROW(check_session_path(dir / "other.json", {}), UsageError) << "another session is not replaced unasked";
    EXPECT_THROW(check_session_path(dir / "other.json", {}, (dir / "s.json").string()), UsageError);
    EXPECT_NO_THROW(check_session_path(dir / "other.json", {}, (dir / "other.json").string())) << "the session's own file takes its edits";
    EXPECT_EQ(default_session_path((dir / "fuel.nii.gz").string()), (dir / "fuel_clusters.json").string());
}

// A two-cluster session on a 2 x 2 SOM, as a run would make it.
ClusterRunOutcome tiny_run() {
    ClusterRunOutcome o;
    ClusterSession& s = o.session;
    s.input = "/data/fuel.nii.gz";
    s.som.size = 2;
    s.neuron_cluster = {0, 0, 1, 1};
    s.centres.k = 2;
    s.centres.dims = 1;
    s.centres.values = {0.2f, 0.8f};
    s.centres.weights = {1, 1};
    s.overview = {{{1, 0, 0}, 0.05f}, {{0, 1, 0}, 0.2f}};
    s.clusters = {{10, 40, 2}, {30, 200, 9}};
    o.visibility.share_after = {0.45, 0.55};
    o.visibility.js_divergence = {0.2, 0.05, 0.001};
    o.seconds = 1.5;
    return o;
}

TEST(ViewerClusterRun, ARunsSessionIsShownAsIfOpenedAndSaysWhichOverviewIsShown) {
    ClusterView v;
    ClusterParams p;
    p.overview.alpha = 0.3;
    const ClusterRunOutcome o = tiny_run();
    EXPECT_NE(run_summary(o, p).find("clustered fuel.nii.gz: 2 clusters"), std::string::npos);
    EXPECT_NE(run_summary(o, p).find("D_JS 0.2000 -> 0.0010; not saved yet"), std::string::npos) << run_summary(o, p);
    show_run(v, o, p, "/out/fuel_clusters.json");
    ASSERT_TRUE(v.session);
    EXPECT_TRUE(v.path.empty()) << "not saved yet";
    EXPECT_EQ(v.save_path, "/out/fuel_clusters.json");
    EXPECT_TRUE(v.active);
    EXPECT_EQ(v.shown, (std::vector<char>{1, 1}));
    EXPECT_EQ(v.styles[1].opacity, 0.2f) << "the run's overview";
    EXPECT_EQ(v.alpha, 0.3) << "the sliders at the run's eq. 4.11";
    auto lines = overview_lines(v);
    ASSERT_GE(lines.size(), 3u);
    EXPECT_NE(lines[0].find("visibility style"), std::string::npos);
    EXPECT_EQ(lines[1], "D_JS to the target 0.2000 -> 0.0010");
    EXPECT_NE(lines[2].find("2 of 2 clusters"), std::string::npos);
    EXPECT_EQ(visibility_share(v, 1), 0.55);
    // The sliders show eq. 4.11 at theirs, and say so; the session's own comes back.
    set_overview(v, 0.1, 0.02);
    EXPECT_TRUE(v.sliders_overview);
    EXPECT_NE(overview_lines(v)[0].find("eq. 4.11 at the sliders' alpha 0.100"), std::string::npos);
    EXPECT_FALSE(visibility_share(v, 1)) << "the shares were measured on the run's overview";
    restore_overview(v);
    EXPECT_EQ(v.styles[1].opacity, 0.2f);
    EXPECT_EQ(visibility_share(v, 1), 0.55);
    // An eq. 4.11 run says so; a session opened from a file does not know its style.
    p.overview.style = OverviewParams::Style::eq411;
    show_run(v, o, p, "x.json");
    EXPECT_NE(overview_lines(v)[0].find("eq. 4.11 style"), std::string::npos);
    EXPECT_NE(run_summary(o, p).find("eq. 4.11 overview"), std::string::npos);
    begin_clusters(v, o.session, "s.json");
    EXPECT_EQ(overview_lines(v), std::vector<std::string>{"overview: as the session file saved it"});
    EXPECT_EQ(v.save_path, "s.json");
    EXPECT_FALSE(visibility_share(v, 0));
}

TEST(ViewerClusterRun, TheRunIsOneOfTheJobsStoppedTogether) {
    Jobs jobs;
    EXPECT_FALSE(jobs.any());
    jobs.cluster_run = std::make_unique<ClusterRunJob>("clustering", JobOwner{}, [](const Progress& p, JobLog&) -> ClusterRunOutcome {
        for (;;) {
            p.throw_if_cancelled("clustering");
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
    });
    EXPECT_EQ(jobs.all().back(), jobs.cluster_run.get());
    EXPECT_TRUE(jobs.any());
    jobs.stop_all();
    EXPECT_FALSE(jobs.any());
}

}  // namespace
}  // namespace vistf::viewer

namespace vistf::test {
namespace {

std::set<std::string> files_in(const std::filesystem::path& dir) {
    std::set<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir)) names.insert(e.path().filename().string());
    return names;
}

// The issue's check: the viewer runs clustering from its tab in a script. The run lands as an
// opened session does (the 3-D view in its overview, "4 clusters" in the status), writes
// nothing until saved, and the saved session opens again; a run is cancelled; a run whose
// session another one replaced while it ran is dropped. At the default size nothing in the
// tab is cut.
TEST(ViewerClustering, TheViewerRunsClusteringFromItsTabInAScript) {
    VISTF_REQUIRE_XVFB();
    const auto vol = std::filesystem::absolute(shared_data("sim/fuel.nii.gz")).lexically_normal();
    VISTF_REQUIRE_SHARED(vol);
    const auto dir = scratch_dir();
    const auto beside = vol.parent_path() / "fuel_clusters.json";  // the save field's default
    const bool beside_before = std::filesystem::exists(beside);
    const auto shown = dir / "shown.png", tf = dir / "tf.png", session = dir / "fuel.json", log = dir / "frames.json";
    const std::string script =
        "[{\"open\": " + json_str(vol) + "}, {\"frames\": 2}, {\"screenshot\": " + json_str(tf) + "}, {\"panel\": \"clusters\"}, "
        "{\"cluster\": {\"som\": 8, \"clusters\": 4, \"sample\": 1}}, {\"expect\": {\"status\": \"clustering fuel.nii.gz into 4 clusters\"}}, "
        "{\"wait\": \"clusters\"}, {\"expect\": {\"status\": \"clustered fuel.nii.gz: 4 clusters\"}}, {\"expect\": {\"status\": \"not saved yet\"}}, "
        "{\"frames\": 3}, {\"screenshot\": " + json_str(shown) + "}, "
        "{\"cluster-toggle\": 2}, {\"save-session\": " + json_str(session) + "}, {\"expect\": {\"status\": \"wrote " + session.string() + "\"}}, "
        // Cancelled: a run long enough to be caught running.
        "{\"cluster\": {\"som\": 64, \"epochs\": 1000}}, {\"frames\": 2}, {\"cancel\": \"clusters\"}, {\"wait\": \"clusters\"}, "
        "{\"expect\": {\"status\": \"clustering cancelled\"}}, {\"expect\": {\"error\": false}}, "
        // Stale: the saved session opened while a run goes on (the volume stays open).
        "{\"cluster\": {\"som\": 8, \"epochs\": 10}}, {\"open\": " + json_str(session) + "}, {\"wait\": \"clusters\"}, "
        "{\"expect\": {\"status\": \"clustering dropped (another clustering session was opened while it ran)\"}}, {\"frames\": 2}]";
    const auto r = run_viewer(dir, script, "--frame-log '" + log.string() + "'");  // the default size
    ASSERT_EQ(r.code, 0) << r.err;
    // The job wrote nothing: only the script's own files and what was asked for are here.
    EXPECT_EQ(files_in(dir), (std::set<std::string>{"script.json", "out.txt", "err.txt", "frames.json", "tf.png", "shown.png", "fuel.json",
                                                     "fuel.som.bin", "fuel.ids.bin"}));
    EXPECT_EQ(std::filesystem::exists(beside), beside_before) << "a session was written beside the volume without being asked";
    // The session saved is the run's, on the volume open.
    const ClusterSession saved = load_session(session);
    EXPECT_EQ(saved.centres.k, 4);
    EXPECT_EQ(saved.input, vol.string());
    EXPECT_EQ(saved.som.size, 8);
    const Volume v = io::read_volume(vol.string());
    EXPECT_EQ(saved.dims, v.dims);
    EXPECT_EQ(saved.ids.size(), v.voxel_count());
    EXPECT_EQ(saved.overview.size(), 4u);
    // The 3-D view showed the clusters in their overview colours, not the TF.
    std::uint32_t w = 0, h = 0, tw = 0, th = 0;
    const auto with_clusters = read_png_rgba(shown, w, h), with_tf = read_png_rgba(tf, tw, th);
    ASSERT_EQ(w, tw);
    ASSERT_EQ(h, th);
    double diff = 0;
    for (std::uint32_t y = 0; y < h / 2; ++y)
        for (std::uint32_t x = 380; x < w; ++x)
            for (int c = 0; c < 3; ++c) {
                const std::size_t i = (std::size_t{y} * w + x) * 4 + static_cast<std::size_t>(c);
                diff += std::abs(int(with_clusters[i]) - int(with_tf[i]));
            }
    EXPECT_GT(diff / (double(h / 2) * (w - 380) * 3), 0.5) << "the 3-D view did not change to the clusters' overview";
    // The frame log saw the job at work, and the tab cut nothing.
    const nlohmann::json frames = read_json(log);
    std::size_t started = 0;
    for (const auto& f : frames["frames"])
        for (const auto& s : f["started"]) started += s == "clustering";
    EXPECT_EQ(started, 3u) << "three runs were started";
    EXPECT_TRUE(frames["clipped"].empty()) << frames["clipped"].dump();
}

}  // namespace
}  // namespace vistf::test
