#include "ui/cli/view_options.hpp"

#include "engine/util/text.hpp"

#include "engine/util/errors.hpp"

namespace vistf::cli {

CameraSpec camera_options(ArgParser& args) {
    CameraSpec cam;
    const auto view = args.value("--view");
    const auto az = args.number("--azimuth", -360, 360), el = args.number("--elevation", -90, 90);
    if (view && (az || el)) throw UsageError("give either --view or --azimuth/--elevation, not both");
    if (view) {
        if (!is_axis_view(*view)) throw UsageError("unknown view \"" + *view + "\" (use +x -x +y -y +z -z)");
        cam.axis_view = *view;
    }
    if (az) cam.azimuth_deg = *az;
    if (el) cam.elevation_deg = *el;
    return cam;
}

ViewFrameOptions frame_options(ArgParser& args) { return parse_view_frame_options(args.value("--up"), args.values("--flip")); }

const char* const kFrameOptionsHelp =
    "  --up AXIS               the grid axis that points up (+x -x +y -y +z -z), for files without an\n"
    "                          orientation or to override it. By default views follow the file's\n"
    "                          patient axes (NIfTI sform/qform, NRRD space directions, DICOM\n"
    "                          orientation): +x the patient's right, +y anterior (--view +y shows\n"
    "                          the face, head up), +z superior; a file without one shows its grid\n"
    "                          axes with +z up. The report's view_frame says which was used\n"
    "  --flip AXIS             mirror a grid axis (x, y or z; repeatable), e.g. for left-handed data\n";

int parse_views(const std::string& text) {
    if (text == "all6") return 6;
    const auto n = text::parse_int(text);
    if (!n || *n < 1 || *n > 1000) throw UsageError("--views takes all6 or a number of viewpoints in 1..1000, got \"" + text + "\"");
    return static_cast<int>(*n);
}

std::array<std::uint32_t, 2> size_option(ArgParser& args) {
    std::array<std::uint32_t, 2> wh{512, 512};
    if (const auto s = args.value("--size")) {
        const auto v = parse_extent(*s, 2, "--size", 16, 8192, "WxH");
        wh = {static_cast<std::uint32_t>(v[0]), static_cast<std::uint32_t>(v[1])};
    }
    return wh;
}

gpu::Context make_context(const GlobalOptions& global) {
    gpu::ContextOptions co;
    co.device_name = global.device;
    return gpu::Context(gpu::with_environment(co));
}

}  // namespace vistf::cli
