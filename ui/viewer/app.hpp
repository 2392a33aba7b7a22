#pragma once
// The viewer program: a GLFW window, the presenter, the engine scene and the panels, run as
// one frame loop. Interactive by default; with a script, it runs the actions one per frame
// and exits (non-zero when an action, an expectation or Vulkan validation failed).
#include <cstdint>
#include <optional>
#include <string>

namespace vistf::viewer {

struct ViewerOptions {
    std::optional<std::string> open;        ///< a volume, or a TF JSON (its "input" is opened too)
    std::optional<std::string> script;      ///< ACTIONS.json
    std::optional<std::string> screenshot;  ///< written once the script (or the first full frame) is done
    std::optional<std::string> frame_log;   ///< JSON of every frame's time and kind, written at exit
    std::uint32_t width = 1280, height = 800;
    std::string device;                     ///< --device, as the CLI's
    std::string series;                     ///< --series, as the CLI's: of a DICOMDIR FILE, N or a UID
};

/// Runs the viewer; returns the process exit code.
int run_viewer(const ViewerOptions& options);

}  // namespace vistf::viewer
