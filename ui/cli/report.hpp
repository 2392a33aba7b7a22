#pragma once
// The --report JSON every subcommand writes: the command, its input and parameters,
// per-stage wall times under "timings_s" (seconds) and its results. Written atomically,
// and only when the command succeeds.
#include <chrono>
#include <initializer_list>
#include <utility>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace vistf::cli {

/// `j` with its floats written as what they mean: 13 significant digits, whole numbers as
/// integers, anything under "timings_s" to 0.1 ms. Every report is written through it.
nlohmann::json tidy_numbers(nlohmann::json j);

class Report {
public:
    /// `path` empty: no report. Fails early (UsageError) if its folder does not exist.
    Report(std::string command, std::optional<std::string> path);

    nlohmann::json& json() { return json_; }
    /// Records the seconds since the previous stage ended (or since construction).
    void stage(const std::string& name);
    /// Records stages timed elsewhere (a pipeline's own timings); the next stage() starts now.
    void stages(std::initializer_list<std::pair<const char*, double>> timed);
    /// Adds "total" and writes the file (if a path was given).
    void write();
    /// Writes the JSON as it is now, without touching "timings_s".
    void write_again();

private:
    using Clock = std::chrono::steady_clock;
    std::string command_;
    std::optional<std::string> path_;
    nlohmann::json json_;
    Clock::time_point start_, last_;
};

}  // namespace vistf::cli
