#pragma once
// Runs build/vistf-viewer on a script under Xvfb, as the viewer's script tests do
// (test_viewer_scripts.cpp, test_viewer_export.cpp).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "tests/support/paths.hpp"
#include "tests/support/run_cli.hpp"

namespace vistf::test {

inline bool have_xvfb() { return std::system("command -v xvfb-run >/dev/null 2>&1") == 0; }

#define VISTF_REQUIRE_XVFB() \
    VISTF_REQUIRE_PRESENT(vistf::test::have_xvfb(), "xvfb-run is missing (scripts/setup.sh installs xvfb)", "skipped: xvfb-run is not installed (apt-get install xvfb xauth)")

/// `xvfb-run -a` searching from a display number of this test process's own: ctest runs
/// tests side by side, and two xvfb-run -a started at once from the same number can take the
/// same display, and one of them fails.
inline std::string xvfb_run() { return "xvfb-run -a -n " + std::to_string(100 + ::getpid() % 4000); }

/// Runs `command` in a shell, its stdout and stderr kept in `dir`.
inline CliResult run_command(const std::filesystem::path& dir, const std::string& command) {
    const std::string cmd = command + " >'" + (dir / "out.txt").string() + "' 2>'" + (dir / "err.txt").string() + "'";
    const int status = std::system(cmd.c_str());
    CliResult r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(dir / "out.txt");
    r.err = slurp(dir / "err.txt");
    return r;
}

/// Writes `script` beside the test's outputs and runs the viewer on it under Xvfb, with
/// Vulkan validation on.
inline CliResult run_viewer(const std::filesystem::path& dir, const std::string& script, const std::string& extra = "--size 1000x700") {
    const auto path = dir / "script.json";
    std::ofstream(path) << script;
    return run_command(dir, "VISTF_VALIDATION=1 " + xvfb_run() + " -s '-screen 0 1600x1000x24' '" + std::string(VISTF_VIEWER) + "' --script '" + path.string() + "' " + extra);
}

/// `p` as a JSON string in a script.
inline std::string json_str(const std::filesystem::path& p) { return "\"" + p.string() + "\""; }

}  // namespace vistf::test
