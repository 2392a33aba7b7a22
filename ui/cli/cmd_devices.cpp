// `vistf devices`: every Vulkan device the loader finds, whether it is usable, and which
// one vistf would choose (and why).
#include <cstdio>

#include "engine/gpu/context.hpp"
#include "engine/io/payload.hpp"
#include "ui/cli/arg_parser.hpp"
#include "ui/cli/commands.hpp"
#include "ui/cli/report.hpp"

namespace vistf::cli {

namespace {
const char* const kHelp =
    "usage: vistf devices [--device NAME] [--report FILE.json]\n"
    "\n"
    "Lists the Vulkan devices found, whether each is usable and which one vistf picks:\n"
    "a discrete GPU if present, else any GPU, else a CPU device (lavapipe). --device NAME\n"
    "(or VISTF_DEVICE) picks the device whose name contains NAME instead. A device must\n"
    "offer Vulkan 1.2, a compute queue, the volume image formats, 256-invocation workgroups,\n"
    "128 MiB allocations and 512 MiB of device memory (its budget, where the driver says).\n"
    "Exit code 4 when no device is usable.\n";
}

int cmd_devices(std::vector<std::string> argv, const GlobalOptions& global) {
    ArgParser args("devices", std::move(argv));
    if (args.flag("--help")) {
        std::fputs(kHelp, stdout);
        return 0;
    }
    Report report("devices", args.value("--report"));
    args.finish();
    gpu::ContextOptions options;
    options.device_name = global.device;
    options = gpu::with_environment(options);
    const auto devices = gpu::survey_devices(options);
    report.stage("survey");

    bool any = false;
    auto& list = report.json()["devices"] = nlohmann::json::array();
    std::printf("%-3s %-40s %-10s %-9s %-10s %-10s %s\n", "", "device", "type", "vulkan", "memory", "max alloc", "status");
    for (const auto& d : devices) {
        std::printf("%-3s %-40s %-10s %-9s %-10s %-10s %s\n", d.chosen ? "*" : "", d.name.c_str(), d.type.c_str(), d.api_version.c_str(),
                    io::format_bytes(static_cast<double>(d.device_memory)).c_str(), io::format_bytes(static_cast<double>(d.max_allocation)).c_str(),
                    d.usable ? d.reason.c_str() : ("unusable: " + d.reason).c_str());
        list.push_back({{"name", d.name}, {"type", d.type}, {"api_version", d.api_version}, {"driver_version", d.driver},
                        {"device_memory_bytes", d.device_memory}, {"max_allocation_bytes", d.max_allocation},
                        {"usable", d.usable}, {"chosen", d.chosen}, {"reason", d.reason}});
        if (d.chosen) {
            report.json()["chosen"] = d.name;
            any = true;
        }
    }
    if (devices.empty()) std::printf("no Vulkan devices found (is mesa-vulkan-drivers installed?)\n");
    report.json()["outputs"] = nlohmann::json::array();  // the report is all it writes
    report.write();
    return any ? 0 : 4;
}

}  // namespace vistf::cli
