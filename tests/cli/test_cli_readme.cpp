// The README's walk-through runs as written: its shell block (between the walkthrough markers)
// is executed from the repository root with build/vistf and out/walkthrough pointed at this
// build and a scratch folder, and each step's output is checked.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>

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
    for (const char* f : {"tooth_tf.json", "tooth.png", "tooth_views.png", "tooth_tf_histogram.png", "tooth_views_px.png", "tooth_above.png",
                          "tooth_edited.json", "tooth_edited.png", "tooth_report.json"})
        EXPECT_TRUE(std::filesystem::exists(w / f)) << f << " was not written";
    // The edit shows: hiding a quarter of the intensities changes the picture.
    std::uint32_t w1 = 0, h1 = 0, w2 = 0, h2 = 0;
    const auto before = read_png_rgba(w / "tooth_above.png", w1, h1), after = read_png_rgba(w / "tooth_edited.png", w2, h2);
    ASSERT_EQ(before.size(), after.size());
    std::size_t changed = 0;
    for (std::size_t i = 0; i < before.size(); ++i) changed += before[i] != after[i];
    EXPECT_GT(changed, before.size() / 100) << "the edited TF renders the same picture";
}

TEST(CliReadme, ClusterWalkThroughRunsAsWritten) {
    VISTF_REQUIRE_SHARED(test::shared_data("ct/engine.nii.gz"));
    const std::string script = walkthrough_script("cluster-walkthrough");
    ASSERT_NE(script.find("build/vistf cluster"), std::string::npos) << "README.md has no cluster walkthrough block";
    const auto dir = test::scratch_dir();
    const std::string runnable = replace_all(replace_all(script, "build/vistf", "'" + std::string(VISTF_CLI) + "' --quiet"), "out/cluster", (dir / "c").string());
    std::ofstream(dir / "cluster.sh") << "set -euo pipefail\n" << runnable;
    const std::string cmd = "cd '" + test::source_dir().string() + "' && bash '" + (dir / "cluster.sh").string() + "' >'" + (dir / "log").string() + "' 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << test::slurp(dir / "log");
    const auto c = dir / "c";
    for (const char* f : {"engine.json", "engine.som.bin", "engine.ids.bin", "engine.png", "engine_umatrix.png", "engine_som.png", "engine_report.json",
                          "block.png", "wider.png", "fused.png"})
        EXPECT_TRUE(std::filesystem::exists(c / f)) << f << " was not written";
    const std::string log = test::slurp(dir / "log");
    EXPECT_NE(log.find("35 clusters over"), std::string::npos) << log;
    EXPECT_NE(test::slurp(c / "engine.json").find("\"block\""), std::string::npos) << "the structure was not saved";
}

// The rule-enhanced TF's walk-through on the ch2 brain: learned from three slices, Dice over
// all slices >= 0.90 (issue goal) and above the interval baseline (0.77).
TEST(CliReadme, RulesWalkThroughRunsAsWritten) {
    if (!std::filesystem::exists("/usr/share/mricron/templates/ch2bet.nii.gz")) {
        if (test::shared_data_required()) FAIL() << "CI installs mricron-data (scripts/setup.sh)";
        GTEST_SKIP() << "skipped: mricron-data is not installed (apt-get install mricron-data)";
    }
    const std::string script = walkthrough_script("rules-walkthrough");
    ASSERT_NE(script.find("build/vistf rules learn"), std::string::npos) << "README.md has no rules walkthrough block";
    const auto dir = test::scratch_dir();
    const std::string runnable = replace_all(replace_all(script, "build/vistf", "'" + std::string(VISTF_CLI) + "' --quiet"), "out/rules", (dir / "r").string());
    std::ofstream(dir / "rules.sh") << "set -euo pipefail\n" << runnable;
    const std::string cmd = "cd '" + test::source_dir().string() + "' && bash '" + (dir / "rules.sh").string() + "' >'" + (dir / "log").string() + "' 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << test::slurp(dir / "log");
    const auto r = dir / "r";
    for (const char* f : {"brain.json", "brain_slices.png", "brain_fitness.png", "brain.nii.gz", "brain_refinement.png", "brain.png", "learn.json", "apply.json"})
        EXPECT_TRUE(std::filesystem::exists(r / f)) << f << " was not written";
    const auto j = nlohmann::json::parse(test::slurp(r / "apply.json"));
    EXPECT_GE(j["dice"].get<double>(), 0.90) << "learned refinement on the ch2 brain";
    EXPECT_GT(j["dice"].get<double>(), j["baseline"]["dice"].get<double>()) << "beats the interval baseline";
    EXPECT_NEAR(j["baseline"]["dice"].get<double>(), 0.77, 0.03);
}
