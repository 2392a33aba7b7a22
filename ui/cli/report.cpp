#include "ui/cli/report.hpp"

#include <filesystem>

#include "engine/util/atomic_file.hpp"
#include "engine/util/errors.hpp"
#include "ui/cli/arg_parser.hpp"

namespace vistf::cli {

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
    if (path_) write_file_atomically(*path_, json_.dump(2) + "\n");
}

}  // namespace vistf::cli

namespace vistf::cli {
void Report::write_again() {
    if (path_) write_file_atomically(*path_, json_.dump(2) + "\n");
}
}  // namespace vistf::cli
