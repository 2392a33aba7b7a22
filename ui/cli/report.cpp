#include "ui/cli/report.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "engine/util/atomic_file.hpp"
#include "engine/util/errors.hpp"
#include "ui/cli/arg_parser.hpp"

namespace vistf::cli {

namespace {

// Floats as what they mean: 13 significant digits (so -100.00000000000007 reads -100, and
// sums still agree to 1e-12), whole numbers as integers (counts), timings to 0.1 ms.
void tidy(nlohmann::json& j, bool timings = false) {
    if (j.is_object()) {
        for (auto& [key, value] : j.items()) tidy(value, timings || key == "timings_s");
    } else if (j.is_array()) {
        for (auto& value : j) tidy(value, timings);
    } else if (j.is_number_float()) {
        double v = j.get<double>();
        if (!std::isfinite(v)) return;
        if (timings) v = std::round(v * 1e4) / 1e4;
        char text[40];
        std::snprintf(text, sizeof text, "%.13g", v);
        v = std::strtod(text, nullptr);
        if (!timings && v == std::floor(v) && std::fabs(v) < 9.0e15) j = static_cast<std::int64_t>(v);
        else j = v;
    }
}

}  // namespace

nlohmann::json tidy_numbers(nlohmann::json j) {
    tidy(j);
    return j;
}

Report::Report(std::string command, std::optional<std::string> path)
    : command_(std::move(command)), path_(std::move(path)), start_(Clock::now()), last_(start_) {
    check_output({"--report", path_, {".json"}});
    json_["command"] = command_;
    json_["timings_s"] = nlohmann::json::object();
}

void Report::stage(const std::string& name) {
    const auto now = Clock::now();
    json_["timings_s"][name] = std::chrono::duration<double>(now - last_).count();
    last_ = now;
}

void Report::stages(std::initializer_list<std::pair<const char*, double>> timed) {
    for (const auto& [name, seconds] : timed) json_["timings_s"][name] = seconds;
    last_ = Clock::now();
}

void Report::write() {
    json_["timings_s"]["total"] = std::chrono::duration<double>(Clock::now() - start_).count();
    if (path_) write_file_atomically(*path_, tidy_numbers(json_).dump(2) + "\n");
}

}  // namespace vistf::cli

namespace vistf::cli {
void Report::write_again() {
    if (path_) write_file_atomically(*path_, tidy_numbers(json_).dump(2) + "\n");
}
}  // namespace vistf::cli
