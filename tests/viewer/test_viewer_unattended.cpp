// The viewer run unattended (a script, --screenshot): a FILE on its command line that does
// not open fails the run with exit 3, as the CLI's bad input does, and no picture is taken
// of the empty window (issue 36 item 10: it exited 0).
#include <gtest/gtest.h>

#include "tests/support/paths.hpp"
#include "tests/viewer/viewer_runner.hpp"

namespace vistf::test {
namespace {

TEST(ViewerUnattended, AFileThatDoesNotOpenFailsTheRun) {
    VISTF_REQUIRE_XVFB();
    const auto dir = scratch_dir();
    const auto missing = dir / "missing.nii", shot = dir / "shot.png";
    auto r = run_command(dir, xvfb_run() + " '" + std::string(VISTF_VIEWER) + "' '" + missing.string() + "' --screenshot '" + shot.string() + "'");
    EXPECT_EQ(r.code, 3) << r.err;
    EXPECT_NE(r.err.find("missing.nii"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(shot));
    std::ofstream(dir / "s.json") << "[{\"panel\": \"tf\"}]";
    r = run_command(dir, xvfb_run() + " '" + std::string(VISTF_VIEWER) + "' '" + missing.string() + "' --script '" + (dir / "s.json").string() + "'");
    EXPECT_EQ(r.code, 3) << r.err;
}

// A patient disc's DICOMDIR of two series: the viewer opens the one --series names, as the
// CLI does; without it the run fails listing them.
TEST(ViewerUnattended, SeriesPicksTheSeriesOfADicomdir) {
    VISTF_REQUIRE_XVFB();
    const auto dir = scratch_dir();
    const std::string disc = (std::filesystem::path(VISTF_SOURCE_DIR) / "tests/corpus/good/dicomdir/DICOMDIR").string();
    const auto shot = dir / "shot.png";
    auto r = run_command(dir, xvfb_run() + " '" + std::string(VISTF_VIEWER) + "' '" + disc + "' --screenshot '" + shot.string() + "'");
    EXPECT_EQ(r.code, 3) << r.err;
    EXPECT_NE(r.err.find("--series"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(shot));
    r = run_command(dir, xvfb_run() + " '" + std::string(VISTF_VIEWER) + "' '" + disc + "' --series 2 --screenshot '" + shot.string() + "'");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(std::filesystem::exists(shot));
}

}  // namespace
}  // namespace vistf::test
