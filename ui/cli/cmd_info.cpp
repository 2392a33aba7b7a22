// `vistf info FILE`: what a volume is — grid, spacing, type, value range, a histogram
// summary and what it will occupy on the device.
#include <cstdio>
#include <string>

#include <cmath>

#include "engine/gpu/context.hpp"
#include "engine/render/gpu_volume.hpp"
#include "engine/util/errors.hpp"
#include "engine/io/dicomdir.hpp"
#include "engine/io/payload.hpp"
#include "engine/io/volume_reader.hpp"
#include "engine/volume/no_data.hpp"
#include "engine/volume/texture_encoding.hpp"
#include "engine/volume/volume_stats.hpp"
#include "ui/cli/arg_parser.hpp"
#include "ui/cli/commands.hpp"
#include "ui/cli/report.hpp"
#include "ui/cli/volume_options.hpp"

namespace vistf::cli {

namespace {

const char* const kHelp =
    "usage: vistf info FILE [--check-device] [--report FILE.json] [raw options]\n"
    "\n"
    "Prints a volume's dimensions, spacing, type, value range, histogram summary and its\n"
    "memory footprint on the device. FILE is .nii/.nii.gz/.hdr, .nrrd/.nhdr, .mha/.mhd,\n"
    ".vti, .slc, a DICOM folder, or a raw file with the options below. Of a DICOMDIR (a disc's\n"
    "index) it lists the patients, studies and series; of one series picked (below), its volume.\n"
    "  --check-device   also open the Vulkan device and check that the volume fits it\n"
    "  --report FILE    write dims, spacing, type, range, histogram, timings_s as JSON\n"
    "\n";

std::string sparkline(const std::vector<std::uint64_t>& h) {
    // Log-scaled so that background peaks do not flatten everything else.
    static const char* levels[] = {" ", "▁", "▂", "▃", "▄", "▅", "▆", "▇", "█"};
    double top = 0;
    for (auto c : h) top = std::max(top, std::log1p(static_cast<double>(c)));
    std::string s;
    for (auto c : h) s += levels[top > 0 ? static_cast<int>(std::round(8 * std::log1p(static_cast<double>(c)) / top)) : 0];
    return s;
}

nlohmann::json device_check(const Volume& v, const TextureEncoding& enc, const GlobalOptions& global) {
    gpu::ContextOptions options;
    options.device_name = global.device;
    gpu::Context ctx(gpu::with_environment(options));
    const auto& lim = ctx.limits();
    const vk::DeviceSize heap = ctx.largest_device_heap(), budget = ctx.device_memory_budget();
    const double bytes = static_cast<double>(volume_image_bytes(v.dims, enc.texel, VolumeImageLayout::x_pairs));
    std::string problem;
    for (int a = 0; a < 3; ++a)
        if (v.dims[a] > lim.maxImageDimension3D)
            problem = "axis " + std::to_string(a) + " has " + std::to_string(v.dims[a]) + " voxels, more than maxImageDimension3D " +
                      std::to_string(lim.maxImageDimension3D);
    if (problem.empty() && bytes > static_cast<double>(budget))
        problem = "needs " + io::format_bytes(bytes) + ", more than the device memory available (" + io::format_bytes(static_cast<double>(budget)) + ")";
    return {{"name", ctx.device_name()}, {"max_image_dimension_3d", lim.maxImageDimension3D},
            {"max_storage_buffer_range", lim.maxStorageBufferRange}, {"device_local_heap_bytes", heap},
            {"device_memory_budget_bytes", budget}, {"max_allocation_bytes", ctx.max_allocation()},
            {"fits", problem.empty()}, {"problem", problem}};
}

// `vistf info DICOMDIR`: patients, studies and series, each series with the N --series takes.
void print_dicomdir(const io::DicomdirListing& l, nlohmann::json& j) {
    std::printf("file      %s (DICOMDIR: %zu patients, %zu studies, %zu series)\n", l.source.c_str(), l.patients.size(), l.studies.size(), l.series.size());
    auto or_none = [](const std::string& s, const char* none) { return s.empty() ? std::string(none) : s; };
    nlohmann::json patients = nlohmann::json::array();
    std::optional<std::size_t> patient, study;
    for (std::size_t i = 0; i < l.series.size(); ++i) {
        const io::DicomdirSeries& s = l.series[i];
        const io::DicomdirStudy& st = l.studies[s.study];
        if (patient != st.patient) {
            patient = st.patient;
            const io::DicomdirPatient& p = l.patients[st.patient];
            std::printf("patient   %s (ID %s)\n", or_none(p.name, "(no name)").c_str(), or_none(p.id, "none").c_str());
            patients.push_back({{"name", p.name}, {"id", p.id}, {"studies", nlohmann::json::array()}});
        }
        if (study != s.study) {
            study = s.study;
            std::printf("  study   %s%s%s  %s\n", or_none(st.description, "(no description)").c_str(), st.date.empty() ? "" : ", ", st.date.c_str(),
                        or_none(st.uid, "(no UID)").c_str());
            patients.back()["studies"].push_back({{"uid", st.uid}, {"id", st.id}, {"date", st.date}, {"description", st.description}, {"series", nlohmann::json::array()}});
        }
        std::printf("    %-4zu  %s%s%s  %s\n", i + 1, io::describe_series(s).c_str(), s.description.empty() ? "" : ", ", s.description.c_str(),
                    or_none(s.uid, "(no UID)").c_str());
        patients.back()["studies"].back()["series"].push_back({{"n", i + 1}, {"uid", s.uid}, {"modality", s.modality}, {"number", s.number},
                                                              {"description", s.description}, {"files", s.files.size()}, {"missing", s.missing},
                                                              {"dims", s.dims}, {"mixed_sizes", s.mixed_sizes}});
    }
    // Patients and studies with no series still count above; they have nothing to open.
    if (l.series.empty()) std::printf("series    none\n");
    else std::printf("open one with --series N (the number before it) or --series UID\n");
    for (const auto& w : l.warnings) std::fprintf(stderr, "vistf: warning: %s\n", w.c_str());
    j["input"] = l.source;
    j["format"] = "dicomdir";
    j["dicomdir"] = {{"patients", patients}, {"series_count", l.series.size()}};
    j["warnings"] = l.warnings;
}

}  // namespace

int cmd_info(std::vector<std::string> argv, const GlobalOptions& global) {
    ArgParser args("info", std::move(argv));
    if (args.flag("--help")) {
        std::fputs(kHelp, stdout);
        std::fputs(kVolumeOptionsHelp, stdout);
        return 0;
    }
    Report report("info", args.value("--report"));
    const bool check_device = args.flag("--check-device");
    const io::ReadOptions read_options = parse_volume_options(args, global);
    const auto files = args.positionals();
    args.finish();
    if (files.size() != 1) throw UsageError("info takes exactly one FILE (see vistf info --help)");

    if (const auto dicomdir = read_options.series.empty() && !read_options.raw ? io::dicomdir_at(files[0]) : std::nullopt) {
        print_dicomdir(io::list_dicomdir(*dicomdir, read_options.progress ? *read_options.progress : Progress::none()),
                       report.json());
        report.stage("read");
        report.json()["outputs"] = nlohmann::json::array();
        report.write();
        return 0;
    }
    const Volume v = io::read_volume(files[0], read_options);
    report.json()["frame"] = v.frame;  // of a 4-D file; frames: how many it holds
    report.json()["frames"] = v.frames;
    report.stage("read");
    const VolumeStats s = compute_stats(v);
    const std::size_t no_data = count_no_data(v);
    const TextureEncoding enc = choose_texture_encoding(v, s.range);
    report.stage("stats");

    const double mib = static_cast<double>(v.byte_count());
    // What the kernels hold on the device: the renderer's x-paired images (levels and gradients),
    // and the magnitude-only images that auto-tf's histograms and visibility share.
    const std::uint64_t render_bytes = volume_image_bytes(v.dims, enc.texel, VolumeImageLayout::x_pairs);
    const std::uint64_t autotf_bytes = volume_image_bytes(v.dims, enc.texel, VolumeImageLayout::magnitude_only);
    std::printf("file      %s (%s)\n", v.source.c_str(), v.format.c_str());
    if (v.frames > 1) std::printf("frame     %lld of %lld (0-based; --frame N picks another)\n", static_cast<long long>(v.frame), static_cast<long long>(v.frames));
    std::printf("dims      %zu x %zu x %zu  (%zu voxels)\n", v.dims[0], v.dims[1], v.dims[2], v.voxel_count());
    std::printf("spacing   %g x %g x %g mm  (extent %.1f x %.1f x %.1f mm)\n", v.spacing[0], v.spacing[1], v.spacing[2],
                v.spacing[0] * v.dims[0], v.spacing[1] * v.dims[1], v.spacing[2] * v.dims[2]);
    std::printf("type      %s  (%s in memory)\n", std::string(scalar_name(v.type)).c_str(), io::format_bytes(mib).c_str());
    std::printf("range     %g ... %g   mean %g   std %g\n", s.range.min, s.range.max, s.mean, s.stddev);
    std::printf("pctiles   1%%: %g  5%%: %g  50%%: %g  95%%: %g  99%%: %g\n", s.percentiles[0], s.percentiles[1], s.percentiles[2],
                s.percentiles[3], s.percentiles[4]);
    if (no_data)
        std::printf("no data   %zu voxels NaN or infinite (%.2f%%): transparent, left out of the range, statistics and histograms\n", no_data,
                    100.0 * static_cast<double>(no_data) / static_cast<double>(v.voxel_count()));
    std::printf("at min    %.1f%% of voxels\n", 100.0 * static_cast<double>(s.at_minimum) / static_cast<double>(v.voxel_count()));
    std::printf("histogram |%s|  (%zu bins, log scale)\n", sparkline(s.histogram).c_str(), s.histogram.size());
    std::printf("device    %s levels%s; with gradients %s to render (x-paired), %s for auto-tf's visibility\n", std::string(enc.texel_name()).c_str(),
                enc.lossless ? " (lossless)" : " (quantised to 65536 levels)", io::format_bytes(static_cast<double>(render_bytes)).c_str(),
                io::format_bytes(static_cast<double>(autotf_bytes)).c_str());
    for (const auto& w : v.warnings) std::fprintf(stderr, "vistf: warning: %s\n", w.c_str());

    auto& j = report.json();
    j["input"] = files[0];
    j["format"] = v.format;
    j["dims"] = {v.dims[0], v.dims[1], v.dims[2]};
    j["spacing"] = {v.spacing[0], v.spacing[1], v.spacing[2]};
    j["type"] = scalar_name(v.type);
    j["range"] = {s.range.min, s.range.max};
    j["voxels"] = v.voxel_count();
    j["nonfinite_voxels"] = no_data;  // NaN or infinite: no data (engine/volume/no_data.hpp)
    j["bytes"] = v.byte_count();
    j["mean"] = s.mean;
    j["std"] = s.stddev;
    j["percentiles"] = nlohmann::json::object();
    for (std::size_t k = 0; k < percentile_levels.size(); ++k) {
        // Appending (not "p" + ...) avoids GCC 12's false -Wrestrict on string concatenation.
        std::string key = "p";
        key += std::to_string(static_cast<int>(percentile_levels[k]));
        j["percentiles"][key] = s.percentiles[k];
    }
    j["fraction_at_min"] = static_cast<double>(s.at_minimum) / static_cast<double>(v.voxel_count());
    j["histogram"] = {{"bins", s.histogram.size()}, {"min", s.range.min}, {"max", s.range.max}, {"counts", s.histogram}};
    j["device_footprint"] = {{"format", enc.texel_name()},
                             {"bytes", render_bytes},
                             {"lossless", enc.lossless},
                             {"layouts",
                              {{"plain", volume_image_bytes(v.dims, enc.texel, VolumeImageLayout::plain)},
                               {"magnitude_only", autotf_bytes},
                               {"x_pairs", render_bytes}}}};
    j["warnings"] = v.warnings;
    if (check_device) {
        const nlohmann::json d = device_check(v, enc, global);
        report.stage("device");
        j["device"] = d;
        std::printf("fits      %s: %s\n", d["name"].get<std::string>().c_str(),
                    d["fits"].get<bool>() ? "yes" : d["problem"].get<std::string>().c_str());
    }
    report.json()["outputs"] = nlohmann::json::array();  // the report is all it writes
    report.write();
    return 0;
}

}  // namespace vistf::cli
