// vistf: importance-driven transfer-function design for medical volume visualization.
// Dispatches to a subcommand and maps errors to exit codes: 0 ok, 2 usage, 3 bad input,
// 4 device error.
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <vulkan/vulkan_raii.hpp>

#include "engine/util/errors.hpp"
#include "engine/util/progress.hpp"
#include "ui/cli/arg_parser.hpp"
#include "ui/cli/commands.hpp"
#include "ui/cli/stderr_progress.hpp"

namespace {

const char* const kUsage =
    "usage: vistf [--device NAME] [--backend vulkan|cuda|auto] [--quiet] [--verbose] COMMAND [options]\n"
    "\n"
    "commands:\n"
    "  devices   list Vulkan devices and which one is used\n"
    "  info      describe a volume: grid, spacing, type, range, histogram, device footprint\n"
    "  render    direct volume rendering (GPU ray casting) to PNG\n"
    "  auto-tf   visibility-driven 2-D transfer function (JS divergence, Newton, CIELAB colours)\n"
    "  ncut      normalized-cut segmentation of a 2-D map (PNG, CSV, .npy)\n"
    "  igm-histogram  the log intensity x gradient-magnitude histogram of a volume (.npy)\n"
    "  cluster   multidimensional TF by two-level clustering (features, SOM, U-matrix cut)\n"
    "  structures  show, edit, save and fuse the clusters of a `vistf cluster` session\n"
    "  rules     rule-enhanced TF: learn rules from labelled slices by a GA, apply them (opacity boost)\n"
    "  tf        export a TF to 3D Slicer, ParaView/VTK or niivue (with what it loses); import theirs\n"
    "  attention fixation maps, AOI attention and ranking, Itti-Koch saliency, benchmark metrics\n"
    "\n"
    "--quiet silences progress (stderr) and the \"wrote ...\" lines (stdout). --verbose also shows\n"
    "what the DICOM decoder (GDCM) itself printed, which is hidden otherwise.\n"
    "Every command takes --help and --report FILE.json. Exit codes: 0 ok, 2 usage error,\n"
    "3 bad input, 4 device error. VISTF_DEVICE picks a device, VISTF_VALIDATION=1 turns on\n"
    "the Vulkan validation layers.\n"
    "--backend (or VISTF_BACKEND) picks what runs the kernels with a CUDA twin (the SOM, the\n"
    "visibility replay): vulkan, cuda (an NVIDIA GPU and a build with CUDA, else exit 4) or\n"
    "auto (the default: Vulkan). Reports say which ran under \"backend\".\n";

int run(int argc, char** argv) {
    using namespace vistf::cli;
    GlobalOptions global;
    std::string backend;  // --backend as given
    int i = 1;
    for (; i < argc && argv[i][0] == '-'; ++i) {
        const std::string a = argv[i];
        if (a == "--help" || a == "-h") {
            std::fputs(kUsage, stdout);
            return 0;
        } else if (a == "--version") {
            std::printf("vistf 0.1.0\n");
            return 0;
        } else if (a == "--quiet") {
            global.quiet = true;
        } else if (a == "--verbose") {
            global.verbose = true;
        } else if (a == "--device" && i + 1 < argc) {
            global.device = argv[++i];
        } else if (a == "--backend" && i + 1 < argc) {
            backend = argv[++i];
        } else {
            throw vistf::UsageError("unknown option \"" + a + "\" before the command (see vistf --help)");
        }
    }
    if (i >= argc) {
        std::fputs(kUsage, stderr);
        return 2;
    }
    const std::string command = argv[i];
    std::vector<std::string> args(argv + i + 1, argv + argc);
    // --device, --backend, --quiet and --verbose are also accepted after the command.
    for (std::size_t k = 0; k < args.size(); ++k) {
        if ((args[k] == "--device" || args[k] == "--backend") && k + 1 < args.size()) {
            (args[k] == "--device" ? global.device : backend) = args[k + 1];
            args.erase(args.begin() + static_cast<std::ptrdiff_t>(k), args.begin() + static_cast<std::ptrdiff_t>(k + 2));
            --k;
        } else if (args[k] == "--quiet" || args[k] == "--verbose") {
            (args[k] == "--quiet" ? global.quiet : global.verbose) = true;
            args.erase(args.begin() + static_cast<std::ptrdiff_t>(k));
            --k;
        }
    }
    refuse_report_over_arguments(args);
    global.backend = vistf::requested_backend(backend);  // a bad name fails every command; CUDA is looked for where it runs
    const vistf::cli::StderrProgress progress(global.quiet);
    global.progress = &progress;
    if (command == "devices") return cmd_devices(args, global);
    if (command == "info") return cmd_info(args, global);
    if (command == "render") return cmd_render(args, global);
    if (command == "ncut") return cmd_ncut(args, global);
    if (command == "auto-tf") return cmd_auto_tf(args, global);
    if (command == "igm-histogram") return cmd_igm_histogram(args, global);
    if (command == "attention") return cmd_attention(args, global);
    if (command == "cluster") return cmd_cluster(args, global);
    if (command == "structures") return cmd_structures(args, global);
    if (command == "rules") return cmd_rules(args, global);
    if (command == "tf") return cmd_tf(args, global);
    if (command == "help") {
        std::fputs(kUsage, stdout);
        return 0;
    }
    throw vistf::UsageError("unknown command \"" + command + "\" (see vistf --help)");
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const vistf::InvalidParameter& e) {
        const bool option = e.name().find(' ') == std::string::npos;
        std::fprintf(stderr, "vistf: error: %s%s must be in %s, got %s\n", option ? "--" : "", e.name().c_str(), e.range().c_str(), e.value().c_str());
        return static_cast<int>(e.code());
    } catch (const vistf::Error& e) {
        std::fprintf(stderr, "vistf: error: %s\n", e.what());
        return static_cast<int>(e.code());
    } catch (const vk::SystemError& e) {
        std::fprintf(stderr, "vistf: Vulkan error: %s\n", e.what());
        return static_cast<int>(vistf::ExitCode::device);
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "vistf: error: out of memory\n");
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "vistf: internal error: %s\n", e.what());
        return 1;
    }
}
