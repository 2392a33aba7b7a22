// `vistf cluster` and `vistf structures` from the command line: a phantom end to end (report,
// images, session, determinism, structures saved, fused and re-weighted), bad input, and the
// labelled CT of ../shared/data.
#include <cmath>
#include <cstring>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/io/bytes.hpp"
#include "engine/render/image_io.hpp"
#include "engine/render/text.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/run_cli.hpp"

using namespace vistf;
using test::run_vistf;

namespace {

using test::q;

// Three nested regions with noise (f32 raw, 28^3) and their labels (u8 raw): air 0 outside.
const char* const kRaw = " --dims 28x28x28 --type f32";
void write_phantom(const std::filesystem::path& volume, const std::filesystem::path& labels) {
    std::ofstream v(volume, std::ios::binary), l(labels, std::ios::binary);
    std::mt19937 rng(1);
    std::normal_distribution<float> noise(0, 15);
    for (int z = 0; z < 28; ++z)
        for (int y = 0; y < 28; ++y)
            for (int x = 0; x < 28; ++x) {
                const double r = std::hypot(x - 13.5, y - 13.5, z - 13.5);
                const int label = r < 5 ? 3 : r < 9 ? 2 : r < 12 ? 1 : 0;
                const float value = static_cast<float>(label == 0 ? 0 : 300 * label) + (label ? noise(rng) : 0.0f);
                v.write(reinterpret_cast<const char*>(&value), 4);
                const auto b = static_cast<std::uint8_t>(label);
                l.write(reinterpret_cast<const char*>(&b), 1);
            }
}

}  // namespace

TEST(CliCluster, FewerClustersThanAskedForAreSaid) {
    const auto dir = test::scratch_dir();
    write_phantom(dir / "p.raw", dir / "l.raw");
    // 64 neurons, of which fewer than 60 take voxels: the cut cannot give 60.
    const auto r = run_vistf("cluster " + q(dir / "p.raw") + " --som 8 --clusters 60 --second-level umatrix-hits --features int,mean --sample 1" +
                             std::string(kRaw) + " -o " + q(dir / "s.json") + " --report " + q(dir / "r.json"));
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = test::read_json(dir / "r.json");
    EXPECT_EQ(j["clusters_requested"], 60);
    ASSERT_LT(j["clusters"].size(), 60u);
    EXPECT_NE(r.err.find("warning: 60 clusters were asked for and " + std::to_string(j["clusters"].size()) + " were found"), std::string::npos) << r.err;
    EXPECT_EQ(j["warnings"].size(), 1u);
}

TEST(CliCluster, PhantomEndToEnd) {
    const auto dir = test::scratch_dir();
    write_phantom(dir / "p.raw", dir / "l.raw");
    const std::string common = " --som 16 --clusters 3 --features int,mean --sample 1" + std::string(kRaw);
    // The labels have a header of their own (the raw options are the volume's).
    std::ofstream(dir / "l.nhdr") << "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 28 28 28\nencoding: raw\ndata file: l.raw\n";
    const auto ok = run_vistf("cluster " + q(dir / "p.raw") + common + " -o " + q(dir / "s.json") + " --overview " + q(dir / "ov.png") +
                              " --report " + q(dir / "r.json") + " --labels " + q(dir / "l.nhdr"));
    ASSERT_EQ(ok.code, 0) << ok.err;
    const auto j = nlohmann::json::parse(test::slurp(dir / "r.json"));
    EXPECT_GT(j["purity"].get<double>(), 0.95);
    EXPECT_GT(j["adjusted_rand"].get<double>(), 0.85);
    for (const char* f : {"nonbackground_voxels", "quantization_error", "topographic_error", "clusters", "hits"}) EXPECT_TRUE(j.contains(f)) << f;
    for (const char* t : {"region_growing", "features", "som", "ncut", "assignment", "total"}) EXPECT_TRUE(j["timings_s"].contains(t)) << t;
    std::size_t inside = 0;
    for (int z = 0; z < 28; ++z)
        for (int y = 0; y < 28; ++y)
            for (int x = 0; x < 28; ++x) inside += std::hypot(x - 13.5, y - 13.5, z - 13.5) < 12;
    EXPECT_EQ(j["nonbackground_voxels"].get<std::size_t>(), inside) << "air around the phantom is background, nothing else";
    ASSERT_EQ(j["clusters"].size(), 3u);
    std::vector<double> means;
    for (const auto& c : j["clusters"]) means.push_back(c["mean_intensity"].get<double>());
    std::sort(means.begin(), means.end());
    EXPECT_NEAR(means[0], 300, 60);
    EXPECT_NEAR(means[2], 900, 60);
    for (const char* f : {"s.json", "s.som.bin", "s.ids.bin", "s_umatrix.png", "s_som.png", "s_legend.png", "s_som_convergence.png", "ov.png"})
        EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
    // The legend sheet ties the pictures to the ids --show takes: one row per cluster.
    EXPECT_EQ(j.value("legend", ""), (dir / "s_legend.png").string());
    if (std::filesystem::exists(dir / "s_legend.png")) {
        std::uint32_t lw = 0, lh = 0;
        read_png_rgba(dir / "s_legend.png", lw, lh);
        EXPECT_GE(lh, 3u * 20u) << "a row for each of the 3 clusters";
    }
    if (has_font()) {
        // The SOM picture is numbered: white ids on dark boxes (no cluster colour is near white:
        // chroma 20 or more keeps one channel below 240).
        std::uint32_t sw = 0, sh = 0;
        const auto som = read_png_rgba(dir / "s_som.png", sw, sh);
        std::size_t white = 0;
        for (std::size_t i = 0; i + 3 < som.size(); i += 4) white += som[i] >= 240 && som[i + 1] >= 240 && som[i + 2] >= 240;
        EXPECT_GT(white, 5u) << "no cluster id is written on the SOM picture";
    }

    // The same seed gives the same clusters.
    ASSERT_EQ(run_vistf("cluster " + q(dir / "p.raw") + common + " -o " + q(dir / "t.json")).code, 0);
    EXPECT_EQ(io::read_file(dir / "s.ids.bin"), io::read_file(dir / "t.ids.bin"));

    // Structures: save one, fuse it, list it, edit a weight.
    const auto s1 = run_vistf("structures " + q(dir / "s.json") + " --show 1,2 --color 1,0,0 --opacity 0.5 --save-structure shell -o " +
                              q(dir / "a.png") + kRaw);
    ASSERT_EQ(s1.code, 0) << s1.err;
    const auto s2 = run_vistf("structures " + q(dir / "s.json") + " --fuse shell --show 3 -o " + q(dir / "b.png") + " --report " + q(dir / "rb.json") + kRaw);
    ASSERT_EQ(s2.code, 0) << s2.err;
    const auto jb = nlohmann::json::parse(test::slurp(dir / "rb.json"));
    EXPECT_EQ(jb["shown_clusters"], nlohmann::json({1, 2, 3}));
    ASSERT_EQ(run_vistf("structures " + q(dir / "s.json") + " --view +z --size 96x64 -o " + q(dir / "top.png") + kRaw).code, 0);
    EXPECT_TRUE(std::filesystem::exists(dir / "top.png"));
    const auto list = run_vistf("structures " + q(dir / "s.json") + " --list");
    ASSERT_EQ(list.code, 0) << list.err;
    EXPECT_NE(list.out.find("structure \"shell\": clusters 1,2"), std::string::npos) << list.out;
    const auto before = io::read_file(dir / "s.ids.bin");
    const auto w = run_vistf("structures " + q(dir / "s.json") + " --weight 2=4 --with 1,3 -o " + q(dir / "c.png") + " --report " + q(dir / "rc.json") + kRaw);
    ASSERT_EQ(w.code, 0) << w.err;
    const auto jc = nlohmann::json::parse(test::slurp(dir / "rc.json"));
    const auto moved = jc["moved_voxels"].get<std::size_t>();
    EXPECT_GT(moved, 0u);
    EXPECT_NE(io::read_file(dir / "s.ids.bin"), before) << "the edit is saved";
    EXPECT_DOUBLE_EQ(jc["clusters"][1]["weight"].get<double>(), 4.0);
    // The moves per cluster are printed and reported: cluster 2 gains what 1 and 3 lose.
    EXPECT_NE(w.out.find("cluster 2's weight is now 4: " + std::to_string(moved) + " voxels moved"), std::string::npos) << w.out;
    ASSERT_EQ(jc["moved_by_cluster"].size(), 3u) << jc.dump();
    std::size_t gained = 0, lost = 0;
    for (const auto& c : jc["moved_by_cluster"]) {
        gained += c["gained"].get<std::size_t>();
        lost += c["lost"].get<std::size_t>();
        const auto id = c["id"].get<std::size_t>();
        EXPECT_EQ(c["voxels_after"].get<std::size_t>(), jc["clusters"][id - 1]["size"].get<std::size_t>());
        EXPECT_EQ(c["voxels_after"].get<std::size_t>() + c["lost"].get<std::size_t>(), c["voxels_before"].get<std::size_t>() + c["gained"].get<std::size_t>());
        EXPECT_NE(w.out.find("cluster " + std::string(id < 10 ? "  " : " ") + std::to_string(id) + ":"), std::string::npos) << w.out;
    }
    EXPECT_EQ(jc["moved_by_cluster"][1]["gained"].get<std::size_t>(), moved);
    EXPECT_EQ(gained, moved);
    EXPECT_EQ(lost, moved);
    // The edit's picture marks the moved voxels: it differs from the same clusters without the mark.
    EXPECT_TRUE(jc["moved_voxels_highlighted"].get<bool>());
    ASSERT_EQ(run_vistf("structures " + q(dir / "s.json") + " --no-highlight -o " + q(dir / "d.png") + kRaw).code, 0);
    std::uint32_t cw = 0, ch = 0, dw = 0, dh = 0;
    const auto marked = read_png_rgba(dir / "c.png", cw, ch), plain = read_png_rgba(dir / "d.png", dw, dh);
    ASSERT_EQ(marked.size(), plain.size());
    std::size_t changed = 0;
    for (std::size_t i = 0; i < marked.size(); i += 4) changed += marked[i] != plain[i] || marked[i + 1] != plain[i + 1] || marked[i + 2] != plain[i + 2];
    EXPECT_GT(changed, marked.size() / 4 / 100) << "the moved voxels are not marked";
}

TEST(CliCluster, RefusesBadInputWithoutWriting) {
    const auto dir = test::scratch_dir();
    write_phantom(dir / "p.raw", dir / "l.raw");
    const std::string in = "cluster " + q(dir / "p.raw") + kRaw + " -o " + q(dir / "s.json");
    for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
             {" --clusters 0", "--clusters"},
             {" --features int,colour", "--features"},
             {" --neighbourhood 4", "--neighbourhood"},
             {" --mode fast", "--mode"},
             {" --som 8 --clusters 65", "--clusters"},
             {" --background-threshold 1e9", "background"},
             {" --alpha 0.9", "--alpha"}}) {
        const auto r = run_vistf(in + args);
        EXPECT_NE(r.code, 0) << args;
        EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
        EXPECT_FALSE(std::filesystem::exists(dir / "s.json")) << args;
    }
    ASSERT_EQ(run_vistf(in + " --som 8 --clusters 3 --features int,gmag").code, 0);
    for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
             {" --show 9 -o x.png", "--show"},
             {" --fuse nothing -o x.png", "--fuse"},
             {" --weight 1=2 -o x.png", "--with"},
             {" --weight 2=2 --with 2 -o x.png", "--with must be in clusters other than the weighted one (2), got 2"},
             {" --weight 1=-2 --with 2 -o x.png", "--weight"},
             {" --save-structure a -o x.png", "--save-structure"},
             {" --view up -o x.png", "view"},
             {" --view +x --azimuth 10 -o x.png", "--view"}}) {
        const auto r = run_vistf("structures " + q(dir / "s.json") + args + kRaw);
        EXPECT_NE(r.code, 0) << args;
        EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
    }
    // A damaged session: exit 3, naming the file.
    const auto ids = io::read_file(dir / "s.ids.bin");
    std::ofstream(dir / "s.ids.bin", std::ios::binary).write(reinterpret_cast<const char*>(ids.data()), static_cast<std::streamsize>(ids.size() / 2));
    const auto r = run_vistf("structures " + q(dir / "s.json") + " -o " + q(dir / "x.png") + kRaw);
    EXPECT_EQ(r.code, 3) << r.err;
    EXPECT_NE(r.err.find("s.json"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
}

TEST(CliCluster, RefusalsBelowTheCliNameTheirOptions) {
    // These checks live in compute/ (shared with Python): exit code and words as the CLI spells them.
    const auto dir = test::scratch_dir();
    write_phantom(dir / "p.raw", dir / "l.raw");
    std::ofstream(dir / "small.nhdr") << "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 14 28 28\nencoding: raw\ndata file: l.raw\n";
    const std::string in = "cluster " + q(dir / "p.raw") + kRaw + " -o " + q(dir / "s.json");
    struct Case {
        std::string args;
        int code;
        std::string says;
    };
    for (const auto& c : std::vector<Case>{
             {" --mode fast", 2, "--mode must be batch or online, got \"fast\""},
             {" --init grid", 2, "--init must be pca or random, got \"grid\""},
             {" --second-level hits", 2, "--second-level must be umatrix or umatrix-hits, got \"hits\""},
             {" --background-threshold 5 --no-background-removal", 2, "give --background-threshold or --no-background-removal, not both"},
             {" --labels " + q(dir / "small.nhdr"), 3, "small.nhdr: its grid 14x28x28 differs from "}}) {
        const auto r = run_vistf(in + c.args);
        EXPECT_EQ(r.code, c.code) << c.args << ": " << r.err;
        EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << ": " << r.err;
        EXPECT_FALSE(std::filesystem::exists(dir / "s.json")) << c.args;
    }
    ASSERT_EQ(run_vistf(in + " --som 8 --clusters 3 --features int,gmag").code, 0);
    const std::string session = "structures " + q(dir / "s.json");
    for (const auto& c : std::vector<Case>{
             {" --color 1,2,0", 2, "--color must be R,G,B in [0, 1], got \"1,2,0\""},
             {" --show 0", 2, "--show must be in cluster ids 1..256, got 0"},
             {" --show 1,x", 2, "--show takes cluster ids separated by commas, got \"1,x\""},
             {" --weight 2", 2, "--weight takes C=VALUE, a cluster id and a weight, got \"2\""},
             {" --weight 2=2e7 --with 1", 2, "--weight must be in (0, 1e6], got 2e+07"},
             {" --weight 1=2", 2, "--with must be in one or more cluster ids, got nothing"},
             {" --with 2", 2, "--with was given without --weight: it applies to a weight edit only"}}) {
        const auto r = run_vistf(session + c.args + " -o " + q(dir / "x.png") + kRaw);
        EXPECT_EQ(r.code, c.code) << c.args << ": " << r.err;
        EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << ": " << r.err;
    }
    // The session's volume on another grid, and a session that names no volume (made from an array).
    std::ofstream(dir / "small_volume.nhdr") << "NRRD0004\ntype: float\ndimension: 3\nsizes: 14 28 28\nendian: little\nencoding: raw\ndata file: p.raw\n";
    auto json = test::read_json(dir / "s.json");
    for (const auto& [input, says] : std::vector<std::pair<std::string, std::string>>{
             {(dir / "small_volume.nhdr").string(), "small_volume.nhdr: its grid differs from the one the session was made on"},
             {"", "s.json was made from a volume in memory (vistf.cluster on an array) and names no volume file to render"}}) {
        json["input"] = input;
        std::ofstream(dir / "s.json") << json.dump();
        const auto r = run_vistf(session + " -o " + q(dir / "x.png"));
        EXPECT_EQ(r.code, 3) << input << ": " << r.err;
        EXPECT_NE(r.err.find(says), std::string::npos) << input << ": " << r.err;
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
}

TEST(CliCluster, LabelledCtPurityAndAdjustedRand) {
    const auto ct = test::shared_data("ct/totalseg/example_ct_sm.nii.gz"), seg = test::shared_data("ct/totalseg/example_seg.nii.gz");
    VISTF_REQUIRE_SHARED(ct);
    const auto dir = test::scratch_dir();
    const auto r = run_vistf("--quiet cluster " + q(ct) + " --labels " + q(seg) + " --som 64 -o " + q(dir / "s.json") + " --report " + q(dir / "r.json"));
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(test::slurp(dir / "r.json"));
    EXPECT_EQ(j["clusters"].size(), 35u);
    // The 42 organ labels cover 100k of the 237k body voxels; measured with this map: purity
    // 0.467, ARI 0.247 (k-means on the same features: 0.460, 0.221; BENCHMARKS.md).
    EXPECT_GT(j["purity"].get<double>(), 0.44);
    EXPECT_GT(j["adjusted_rand"].get<double>(), 0.21);
    EXPECT_GT(j["nonbackground_voxels"].get<std::size_t>(), 200000u);
}

TEST(CliCluster, TheOverviewIsBalancedByVisibilityAndTheReportSaysHow) {
    // The nested phantom: eq. 4.11 makes the bright inner regions the most opaque; the
    // visibility style gives each of the clusters a share and lowers D_JS.
    const auto dir = test::scratch_dir();
    write_phantom(dir / "p.raw", dir / "l.raw");
    const std::string common = "cluster " + q(dir / "p.raw") + " --som 8 --clusters 4 --features int,mean --sample 1" + std::string(kRaw);
    const auto vis = run_vistf(common + " -o " + q(dir / "v.json") + " --overview " + q(dir / "v.png") + " --report " + q(dir / "v_report.json"));
    ASSERT_EQ(vis.code, 0) << vis.err;
    const auto eq = run_vistf(common + " -o " + q(dir / "e.json") + " --overview eq411 --overview " + q(dir / "e.png") + " --report " + q(dir / "e_report.json"));
    ASSERT_EQ(eq.code, 0) << eq.err;
    const auto v = test::read_json(dir / "v_report.json"), e = test::read_json(dir / "e_report.json");
    EXPECT_EQ(v["overview"]["style"], "visibility");
    EXPECT_EQ(e["overview"]["style"], "eq411");
    EXPECT_EQ(v["overview"]["importance"], "uniform");
    EXPECT_DOUBLE_EQ(e["overview"]["js_divergence_after"].get<double>(), e["overview"]["js_divergence_before"].get<double>());
    EXPECT_DOUBLE_EQ(v["overview"]["js_divergence_before"].get<double>(), e["overview"]["js_divergence_before"].get<double>());
    EXPECT_LT(v["overview"]["js_divergence_after"].get<double>(), 0.5 * v["overview"]["js_divergence_before"].get<double>());
    EXPECT_EQ(v["overview"]["js_divergence"].size(), 12u);
    for (const auto* j : {&v, &e}) {
        double total = 0;
        std::size_t seen = 0;
        for (const auto& c : (*j)["clusters"]) {
            ASSERT_TRUE(c.contains("visibility_share") && c.contains("opacity")) << c.dump();
            total += c["visibility_share"].get<double>();
            seen += c["visibility_share"].get<double>() >= 0.01;
        }
        EXPECT_NEAR(total, 1.0, 1e-9) << "every cluster's share is reported";
        EXPECT_EQ((*j)["overview"]["clusters_above_1_percent"], seen);
    }
    EXPECT_GE(v["overview"]["clusters_above_1_percent"].get<int>(), e["overview"]["clusters_above_1_percent"].get<int>());
    // The session keeps the balanced opacities, which structures shows.
    EXPECT_NEAR(test::read_json(dir / "v.json")["clusters"][0]["opacity"].get<double>(), v["clusters"][0]["opacity"].get<double>(), 1e-6);
}

TEST(CliCluster, OverviewStyleAndImportanceAreChecked) {
    const auto dir = test::scratch_dir();
    write_phantom(dir / "p.raw", dir / "l.raw");
    const std::string common = "cluster " + q(dir / "p.raw") + " --som 8 --clusters 4 --features int,mean --sample 1" + std::string(kRaw) + " -o " + q(dir / "s.json");
    const auto two = run_vistf(common + " --overview " + q(dir / "a.png") + " --overview " + q(dir / "b.png"));
    EXPECT_EQ(two.code, 2);
    EXPECT_NE(two.err.find("one picture"), std::string::npos) << two.err;
    {
        std::ofstream(dir / "bad.json") << "{\"weights\": 3}";
    }
    const auto bad = run_vistf(common + " --importance " + q(dir / "bad.json"));
    EXPECT_EQ(bad.code, 3);
    EXPECT_NE(bad.err.find("bad.json"), std::string::npos) << bad.err;
    {
        std::ofstream(dir / "short.json") << "[1, 2]";
    }
    const auto few = run_vistf(common + " --importance " + q(dir / "short.json"));
    EXPECT_EQ(few.code, 3) << "the file does not fit the clustering";
    EXPECT_NE(few.err.find("short.json: 2 weights for 4 clusters"), std::string::npos) << few.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "s.json")) << "nothing is written when the importance is refused";
    const auto floor = run_vistf(common + " --size-floor 1");
    EXPECT_EQ(floor.code, 2);
    {
        std::ofstream(dir / "w.json") << "[0, 0, 1, 1]";
    }
    const auto weights = run_vistf(common + " --importance " + q(dir / "w.json") + " --report " + q(dir / "w_report.json"));
    ASSERT_EQ(weights.code, 0) << weights.err;
    const auto w = test::read_json(dir / "w_report.json");
    EXPECT_EQ(w["clusters"][0]["visibility_share"].get<double>(), 0.0) << "a cluster of weight 0 gets no share";
    EXPECT_EQ(w["clusters"][1]["visibility_share"].get<double>(), 0.0);
}
