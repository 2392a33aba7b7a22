// vistf-viewer: the desktop program (GLFW + Vulkan + Dear ImGui) over the same engine as the CLI.
#include <cstdio>
#include <string>
#include <vector>

#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"
#include "ui/viewer/app.hpp"

namespace {

const char* const kHelp =
    "usage: vistf-viewer [FILE | TF.json] [--series N|UID] [--script ACTIONS.json] [--screenshot OUT.png] [--size WxH] [--device NAME]\n"
    "\n"
    "Interactive volume rendering: the 3-D view (drag: left orbit, right zoom, middle or shift+left\n"
    "pan; wheel zoom), axial, coronal and sagittal slices with window/level, TF presets and files\n"
    "(and Export... for Slicer, ParaView/VTK and niivue, with the loss), and the automatic TF of\n"
    "vistf auto-tf with progress and cancel. FILE is any volume vistf reads (or drop one on the\n"
    "window); a TF.json written by vistf opens the volume it was made for as well.\n"
    "  --series N|UID      of a DICOMDIR FILE, the series to open (as `vistf info DICOMDIR` lists\n"
    "                      them; the file tab's series field)\n"
    "  --script A.json     run the actions of A.json one per frame, then exit (README: the viewer)\n"
    "  --screenshot P.png  write the whole window once it is drawn at full quality, then exit\n"
    "                      (after the script, with --script)\n"
    "  --size WxH          window size, default 1280x800\n"
    "  --frame-log F.json  write each frame's duration and kind (coarse, full, ui) at exit\n"
    "  --device NAME       the Vulkan device to render on (substring of its name; VISTF_DEVICE)\n"
    "Headless: xvfb-run -a -s \"-screen 0 1600x1000x24\" vistf-viewer ... (Debian's xvfb).\n"
    "Exit status: 0, 1 when a script action or Vulkan validation (VISTF_VALIDATION=1) failed,\n"
    "2 for usage errors, 4 without a display or a usable Vulkan device.\n";

}  // namespace

int main(int argc, char** argv) {
    using namespace vistf;
    viewer::ViewerOptions o;
    try {
        std::vector<std::string> args(argv + 1, argv + argc);
        for (std::size_t i = 0; i < args.size(); ++i) {
            const std::string& a = args[i];
            const auto value = [&]() -> std::string {
                if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
                return args[++i];
            };
            if (a == "--help" || a == "-h") {
                std::fputs(kHelp, stdout);
                return 0;
            } else if (a == "--script") o.script = value();
            else if (a == "--screenshot") {
                o.screenshot = value();
                if (!o.screenshot->ends_with(".png")) throw UsageError("--screenshot writes a .png, got \"" + *o.screenshot + "\"");
            } else if (a == "--size") {
                const std::string s = value();
                const auto parts = text::split(s, "x");
                const auto w = parts.size() == 2 ? text::parse_double(parts[0]) : std::nullopt;
                const auto h = parts.size() == 2 ? text::parse_double(parts[1]) : std::nullopt;
                if (!w || !h || *w < 400 || *h < 300 || *w > 8192 || *h > 8192 || *w != static_cast<int>(*w) || *h != static_cast<int>(*h))
                    throw UsageError("--size must be WxH with 400..8192 x 300..8192 pixels, got \"" + s + "\"");
                o.width = static_cast<std::uint32_t>(*w);
                o.height = static_cast<std::uint32_t>(*h);
            } else if (a == "--device") o.device = value();
            else if (a == "--series") o.series = value();
            else if (a == "--frame-log") {
                o.frame_log = value();
                if (!o.frame_log->ends_with(".json")) throw UsageError("--frame-log writes a .json, got \"" + *o.frame_log + "\"");
            }
            else if (a.starts_with("-")) throw UsageError("unknown option " + a + " (see vistf-viewer --help)");
            else if (o.open) throw UsageError("vistf-viewer opens one FILE, got \"" + *o.open + "\" and \"" + a + "\"");
            else o.open = a;
        }
        return viewer::run_viewer(o);
    } catch (const Error& e) {
        std::fprintf(stderr, "vistf-viewer: %s\n", e.what());
        return static_cast<int>(e.code());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "vistf-viewer: %s\n", e.what());
        return 1;
    }
}
