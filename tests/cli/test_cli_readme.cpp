// The README's walk-through runs as written: its shell block (between the walkthrough markers)
// is executed from the repository root with build/vistf and out/walkthrough pointed at this
// build and a scratch folder, and each step's output is checked.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>

#include "engine/render/image_io.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/run_cli.hpp"

using namespace vistf;

namespace {

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
    return s;
}

// The ```sh block between <!-- walkthrough:begin --> and <!-- walkthrough:end -->.
std::string walkthrough_script() {
    const std::string readme = test::slurp(test::source_dir() / "README.md");
    const auto begin = readme.find("<!-- walkthrough:begin -->"), end = readme.find("<!-- walkthrough:end -->");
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
