#pragma once
// Options of the commands that render one view of their result (cluster, structures, rules):
// --view V | --azimuth A --elevation E and --size WxH, and the GPU context of --device.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>

#include "engine/gpu/context.hpp"
#include "engine/render/camera.hpp"
#include "engine/render/view_frame.hpp"
#include "engine/util/sibling_path.hpp"
#include "ui/cli/arg_parser.hpp"
#include "ui/cli/commands.hpp"

namespace vistf::cli {

/// --view V or --azimuth A --elevation E, as `vistf render` takes them (one view).
CameraSpec camera_options(ArgParser& args);
/// --up AXIS and --flip AXIS (repeatable): how the grid faces the viewer (view_frame.hpp);
/// resolve with view_frame(volume.patient_axes, options) once the volume is read.
ViewFrameOptions frame_options(ArgParser& args);
/// The help lines of --up and --flip.
extern const char* const kFrameOptionsHelp;
/// --views as render and auto-tf both take it: "all6" (the six axis views) or a count N in
/// 1..1000 (6: the axis views; otherwise N viewpoints evenly spread on a sphere). Throws a
/// UsageError naming --views.
int parse_views(const std::string& text);
/// --size WxH, default 512x512.
std::array<std::uint32_t, 2> size_option(ArgParser& args);
gpu::Context make_context(const GlobalOptions& global);
using vistf::beside;  // engine/util/sibling_path.hpp

}  // namespace vistf::cli
