// The README's walk-through runs as written: its shell block (between the walkthrough markers)
// is executed from the repository root with build/vistf and out/walkthrough pointed at this
// build and a scratch folder, and each step's output is checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "engine/render/image_io.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/run_cli.hpp"

using namespace vistf;

namespace {

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
    return s;
}

// The ```sh block between <!-- NAME:begin --> and <!-- NAME:end -->.
std::string walkthrough_script(const std::string& name = "walkthrough") {
    const std::string readme = test::slurp(test::source_dir() / "README.md");
    const auto begin = readme.find("<!-- " + name + ":begin -->"), end = readme.find("<!-- " + name + ":end -->");
    if (begin == std::string::npos || end == std::string::npos || end < begin) return "";
    const std::string block = readme.substr(begin, end - begin);
    const auto open = block.find("```sh\n"), close = block.rfind("```");
    if (open == std::string::npos || close <= open) return "";
    return block.substr(open + 6, close - open - 6);
}

// Runs the README block `name` from the repository root, build/vistf being this build's (with
// --quiet) and `folder` (e.g. "out/cluster") the scratch folder `out`. Returns the log.
std::string run_block(const std::string& name, const std::string& needle, const std::string& folder, const std::filesystem::path& out) {
    const std::string script = walkthrough_script(name);
    EXPECT_NE(script.find(needle), std::string::npos) << "README.md has no " << name << " block";
    const auto dir = out.parent_path();
    const std::string runnable = replace_all(replace_all(script, "build/vistf", "'" + std::string(VISTF_CLI) + "' --quiet"), folder, out.string());
    std::ofstream(dir / (name + ".sh")) << "set -euo pipefail\n" << runnable;
    const std::string cmd = "cd '" + test::source_dir().string() + "' && bash '" + (dir / (name + ".sh")).string() + "' >'" + (dir / "log").string() + "' 2>&1";
    const int status = std::system(cmd.c_str());
    const std::string log = test::slurp(dir / "log");
    EXPECT_EQ(status, 0) << log;
    return log;
}

}  // namespace

TEST(CliReadme, WalkThroughRunsAsWritten) {
    VISTF_REQUIRE_SHARED(test::shared_data("ct/tooth.nrrd"));
    const std::string script = walkthrough_script();
    ASSERT_FALSE(script.empty()) << "README.md has no walkthrough block";
    ASSERT_NE(script.find("build/vistf auto-tf"), std::string::npos);
    const auto dir = test::scratch_dir();
    const std::string runnable = replace_all(replace_all(script, "build/vistf", "'" + std::string(VISTF_CLI) + "'"), "out/walkthrough", (dir / "w").string());
    std::ofstream(dir / "walkthrough.sh") << "set -euo pipefail\n" << runnable;
    const std::string cmd = "cd '" + test::source_dir().string() + "' && bash '" + (dir / "walkthrough.sh").string() + "' >'" +
                            (dir / "log").string() + "' 2>&1";
    const int status = std::system(cmd.c_str());
    ASSERT_EQ(status, 0) << test::slurp(dir / "log");
    const auto w = dir / "w";
    for (const char* f : {"tooth_tf.json", "tooth.png", "tooth_views.png", "tooth_tf_histogram.png", "tooth_sheet.png", "tooth_sheet_px.png", "tooth_above.png",
                          "tooth_edited.json", "tooth_edited.png", "tooth_report.json"})
        EXPECT_TRUE(std::filesystem::exists(w / f)) << f << " was not written";
    // auto-tf --render's sheet and render --views all6's have one layout and size.
    std::uint32_t sw1 = 0, sh1 = 0, sw2 = 0, sh2 = 0;
    read_png_rgba(w / "tooth_views.png", sw1, sh1);
    read_png_rgba(w / "tooth_sheet.png", sw2, sh2);
    EXPECT_EQ(sw1, sw2);
    EXPECT_EQ(sh1, sh2);
    // The edit shows: hiding a third of the intensities changes the picture.
    std::uint32_t w1 = 0, h1 = 0, w2 = 0, h2 = 0;
    const auto before = read_png_rgba(w / "tooth_above.png", w1, h1), after = read_png_rgba(w / "tooth_edited.png", w2, h2);
    ASSERT_EQ(before.size(), after.size());
    std::size_t changed = 0;
    for (std::size_t i = 0; i < before.size(); ++i) changed += before[i] != after[i];
    EXPECT_GT(changed, before.size() / 100) << "the edited TF renders the same picture";
}

TEST(CliReadme, ClusterWalkThroughRunsAsWritten) {
    VISTF_REQUIRE_SHARED(test::shared_data("ct/engine.nii.gz"));
    const auto c = test::scratch_dir() / "c";
    const std::string log = run_block("cluster-walkthrough", "build/vistf cluster", "out/cluster", c);
    ASSERT_FALSE(HasFailure());
    for (const char* f : {"engine.json", "engine.som.bin", "engine.ids.bin", "engine.png", "engine_umatrix.png", "engine_som.png", "engine_legend.png",
                          "engine_report.json", "block.png", "wider.png", "wider_report.json", "fused.png"})
        EXPECT_TRUE(std::filesystem::exists(c / f)) << f << " was not written";
    EXPECT_NE(log.find("35 clusters over"), std::string::npos) << log;
    EXPECT_NE(test::slurp(c / "engine.json").find("\"block\""), std::string::npos) << "the structure was not saved";
    // Issue 36: the weight example must do what its comment says: every cluster named in
    // --with gives up voxels to the weighted one, and the picture marks them.
    const std::string script = walkthrough_script("cluster-walkthrough");
    std::smatch edit;
    ASSERT_TRUE(std::regex_search(script, edit, std::regex(R"(--weight (\d+)=\S+ --with ([\d,]+))"))) << script;
    const auto wider = nlohmann::json::parse(test::slurp(c / "wider_report.json"));
    ASSERT_TRUE(wider.contains("moved_by_cluster")) << "the report does not say which clusters gave up voxels";
    std::map<int, std::size_t> lost;
    for (const auto& m : wider["moved_by_cluster"]) lost[m["id"].get<int>()] = m["lost"].get<std::size_t>();
    std::istringstream with(edit[2].str());
    for (std::string id; std::getline(with, id, ',');) EXPECT_GT(lost[std::stoi(id)], 0u) << "cluster " << id << " gave up no voxels";
    EXPECT_GT(wider["moved_voxels"].get<std::size_t>(), 5000u) << "too few voxels move for the picture to show it";
    EXPECT_TRUE(wider["moved_voxels_highlighted"].get<bool>());
    EXPECT_NE(log.find("cluster " + edit[1].str() + "'s weight is now"), std::string::npos) << log;
}

// The rule-enhanced TF's walk-through on the ch2 brain: learned from three slices, Dice over
// all slices >= 0.90 (issue goal) and above the interval baseline (0.77).
TEST(CliReadme, RulesWalkThroughRunsAsWritten) {
    if (!std::filesystem::exists("/usr/share/mricron/templates/ch2bet.nii.gz")) {
        if (test::shared_data_required()) FAIL() << "CI installs mricron-data (scripts/setup.sh)";
        GTEST_SKIP() << "skipped: mricron-data is not installed (apt-get install mricron-data)";
    }
    const auto r = test::scratch_dir() / "r";
    run_block("rules-walkthrough", "build/vistf rules learn", "out/rules", r);
    ASSERT_FALSE(HasFailure());
    for (const char* f : {"brain.json", "brain_slices.png", "brain_fitness.png", "brain.nii.gz", "brain_refinement.png", "brain.png", "learn.json", "apply.json"})
        EXPECT_TRUE(std::filesystem::exists(r / f)) << f << " was not written";
    const auto j = nlohmann::json::parse(test::slurp(r / "apply.json"));
    EXPECT_GE(j["dice"].get<double>(), 0.90) << "learned refinement on the ch2 brain";
    EXPECT_GT(j["dice"].get<double>(), j["baseline"]["dice"].get<double>()) << "beats the interval baseline";
    EXPECT_NEAR(j["baseline"]["dice"].get<double>(), 0.77, 0.03);
}

// The attention examples on the shared OSIE data, with the AOIs shipped in assets/attention.
TEST(CliReadme, AttentionExamplesRunAsWritten) {
    VISTF_REQUIRE_SHARED(test::shared_attention("osie/1001.jpg"));
    const auto a = test::scratch_dir() / "a";
    run_block("attention-walkthrough", "build/vistf attention rank", "out/attention", a);
    ASSERT_FALSE(HasFailure());
    for (const char* f : {"map.png", "over.png", "sal.png", "sal_over.png", "score.json", "aoi.json", "rank.csv", "1001_attention.png", "1009_attention.png"})
        EXPECT_TRUE(std::filesystem::exists(a / f)) << f << " was not written";
    const auto aoi = nlohmann::json::parse(test::slurp(a / "aoi.json"));
    ASSERT_EQ(aoi["aois"].size(), 3u);
    EXPECT_EQ(aoi["aois"][0]["name"], "plate");
    EXPECT_GT(aoi["aois"][0]["ap"].get<double>(), 40);  // most of the looking went to the breakfast
    const std::string csv = test::slurp(a / "rank.csv");
    EXPECT_NE(csv.find("ap_centre"), std::string::npos) << csv;
    EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5) << csv;  // a header and four images
}

// The README's command table names every option that a command's --help lists (the volume
// options all readers share are documented with the formats).
TEST(CliReadme, CommandTableListsEveryHelpOption) {
    const std::string readme = test::slurp(test::source_dir() / "README.md");
    const auto begin = readme.find("## Commands"), end = readme.find("Conventions for every command");
    ASSERT_TRUE(begin != std::string::npos && end != std::string::npos && end > begin);
    const std::string table = readme.substr(begin, end - begin);
    const std::regex option("(^|[ \\[|(])(--[a-z][a-z0-9-]*)");
    for (const std::string command : {"info", "render", "auto-tf", "ncut", "igm-histogram", "cluster", "structures", "rules learn", "rules apply",
                                      "attention fixmap", "attention aoi", "attention rank", "attention saliency", "attention score"}) {
        const auto r = test::run_vistf(command + " --help");
        ASSERT_EQ(r.code, 0) << command;
        // The volume options (--frame, the raw layout) every reader takes are under "Formats".
        const std::string own = r.out.substr(0, r.out.find("  --frame N"));
        for (std::sregex_iterator it(own.begin(), own.end(), option), stop; it != stop; ++it) {
            const std::string name = (*it)[2];
            if (name == "--help" || name == "--report") continue;  // every command's, in the conventions below the table
            EXPECT_TRUE(std::regex_search(table, std::regex(name + "([^a-z0-9-]|$)"))) << command << " --help lists " << name << ", the README's table does not";
        }
    }
}

// The README's set-up block is the two commands a user runs, and CI reads its commands out
// of that block (so the two cannot drift apart): one set-up, one test command on its build.
TEST(CliReadme, SetUpBlockIsWhatCiRuns) {
    const std::string readme = test::slurp(test::source_dir() / "README.md");
    const auto begin = readme.find("<!-- setup:begin -->"), end = readme.find("<!-- setup:end -->");
    ASSERT_TRUE(begin != std::string::npos && end != std::string::npos && end > begin) << "README.md has no set-up block";
    std::vector<std::string> commands;
    std::istringstream lines(readme.substr(begin, end - begin));
    for (std::string line; std::getline(lines, line);)
        if (!line.empty() && !line.starts_with("<!--") && !line.starts_with("```")) commands.push_back(line);
    ASSERT_EQ(commands.size(), 2u) << "two commands do all the set-up";
    EXPECT_TRUE(commands[0].starts_with("scripts/setup.sh ")) << commands[0];
    EXPECT_TRUE(commands[1].starts_with("ctest --test-dir build ")) << commands[1];
    const std::string ci = test::slurp(test::source_dir() / ".ci/run");
    EXPECT_NE(ci.find("/<!-- setup:begin -->/,/<!-- setup:end -->/p' README.md"), std::string::npos) << ".ci/run does not run the README's block";
}
