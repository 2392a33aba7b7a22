#pragma once
// Every `vistf` subcommand: takes its arguments (after the subcommand name), returns the
// exit code, throws vistf::Error for usage/input/device failures.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/gpu/backend.hpp"
#include "engine/util/progress.hpp"

namespace vistf::cli {

struct GlobalOptions {
    std::string device;  ///< --device NAME
    /// --backend / VISTF_BACKEND as asked; the commands that run kernels with a CUDA twin
    /// (auto-tf, cluster) resolve it (resolve_backend), so that no other command needs CUDA.
    Backend backend = Backend::automatic;
    bool quiet = false;  ///< --quiet: no progress on stderr, no "wrote ..." lines on stdout
    bool verbose = false;  ///< --verbose: the DICOM decoder's own messages on stderr too
    /// Where long work reports (stderr lines, Ctrl-C cancels): set by main.
    const Progress* progress = &Progress::none();
};

/// A line for the user on stdout ("wrote ..."), printf-style; nothing under --quiet.
void tell(const GlobalOptions& global, const char* format, ...) __attribute__((format(printf, 2, 3)));
/// Each warning on stderr ("vistf: warning: ...", also under --quiet) and in the report's
/// "warnings".
void warn(const std::vector<std::string>& warnings, nlohmann::json& report);

int cmd_devices(std::vector<std::string> args, const GlobalOptions& global);
int cmd_info(std::vector<std::string> args, const GlobalOptions& global);
int cmd_render(std::vector<std::string> args, const GlobalOptions& global);
int cmd_ncut(std::vector<std::string> args, const GlobalOptions& global);
int cmd_auto_tf(std::vector<std::string> args, const GlobalOptions& global);
int cmd_igm_histogram(std::vector<std::string> args, const GlobalOptions& global);
int cmd_attention(std::vector<std::string> args, const GlobalOptions& global);
int cmd_cluster(std::vector<std::string> args, const GlobalOptions& global);
int cmd_structures(std::vector<std::string> args, const GlobalOptions& global);
int cmd_rules(std::vector<std::string> args, const GlobalOptions& global);
int cmd_tf(std::vector<std::string> args, const GlobalOptions& global);

}  // namespace vistf::cli
