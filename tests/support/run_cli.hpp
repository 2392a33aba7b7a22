#pragma once
// Runs build/vistf as a user would, capturing exit code, stdout and stderr.
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

#include <nlohmann/json.hpp>

namespace vistf::test {

struct CliResult {
    int code = -1;
    std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
    std::ifstream f(p);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

/// The JSON file `p` (a --report), parsed.
inline nlohmann::json read_json(const std::filesystem::path& p) { return nlohmann::json::parse(slurp(p)); }

/// `p` in single quotes, as one shell word.
inline std::string q(const std::filesystem::path& p) { return "'" + p.string() + "'"; }

/// `args` is appended to the vistf path as shell words (quote paths yourself if needed).
inline CliResult run_vistf(const std::string& args, const std::string& env = "") {
    const auto dir = std::filesystem::temp_directory_path() / "vistf-tests";
    std::filesystem::create_directories(dir);
    const auto out = dir / ("cli." + std::to_string(::getpid()) + ".out"), err = dir / ("cli." + std::to_string(::getpid()) + ".err");
    const std::string cmd = env + (env.empty() ? "" : " ") + "'" + std::string(VISTF_CLI) + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "'";
    const int status = std::system(cmd.c_str());
    CliResult r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
}

}  // namespace vistf::test
