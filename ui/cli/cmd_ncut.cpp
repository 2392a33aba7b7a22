// `vistf ncut MAP --k K -o labels.png`: normalized-cut segmentation of a 2-D map, and
// `vistf igm-histogram FILE -o hist.npy`: the log IGM histogram of a volume, the map the
// colour TF segments.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "compute/autotf/diagnostics.hpp"
#include "compute/histogram/igm_histogram.hpp"
#include "compute/ncut/ncut.hpp"
#include "compute/ncut/ncut_images.hpp"
#include "compute/ncut/ncut_inputs.hpp"
#include "engine/io/map_io.hpp"
#include "engine/io/volume_reader.hpp"
#include "engine/render/image_io.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"
#include "ui/cli/arg_parser.hpp"
#include "ui/cli/commands.hpp"
#include "ui/cli/report.hpp"
#include "ui/cli/volume_options.hpp"

namespace vistf::cli {

namespace {

const char* const kNcutHelp =
    "usage: vistf ncut MAP --k K -o LABELS.png [options] [--report FILE.json]\n"
    "\n"
    "Normalized-cut segmentation (Shi & Malik) of a 2-D map: a 16-bit grey PNG, a float CSV\n"
    "(one row per line) or a 2-D float .npy. NaN pixels are left out.\n"
    "  --k K                  number of segments (default 10)\n"
    "  --radius R             pixels at distance <= R are joined (default 1: 4-neighbours; for\n"
    "                         noisy maps a wider graph, R = 5 as in Shi & Malik, segments better)\n"
    "  --sigma-i S            value scale of the affinity (default 0.1 x value range)\n"
    "  --sigma-x S            distance scale in pixels (default R)\n"
    "  --method multiclass|recursive   Yu-Shi discretisation (default) or recursive 2-way cuts\n"
    "  --eigen-method auto|shift-invert|lanczos|dense   eigensolver (default auto: shift-invert\n"
    "                         where the sparse factor stays small, i.e. R < 2; otherwise\n"
    "                         Chebyshev-filtered Lanczos on products W x; dense for tiny maps)\n"
    "  --tolerance T          eigenvector residual |Mv - lambda v| (default 1e-3)\n"
    "  --restarts N           seeded starts of the multiclass discretisation; the lowest Ncut is\n"
    "                         kept, after refinement on graphs of up to 8 M edges (default: 4\n"
    "                         at k <= 10, fewer as k grows, 1 from k = 21)\n"
    "  --no-refine            skip the greedy refinement of the labels on the graph (single\n"
    "                         pixels, then a segment's pixels within tiles of 8, 4, 2 together)\n"
    "  --mask FILE            a map of the same size; pixels <= 0 there are left out\n"
    "  --seed N               seed of the random choices (default 0)\n"
    "  --overlay OUT.png      the input map in grey with the segments' boundaries in red\n"
    "Graph: pixels at 0 < distance <= R are joined (no self-loops) by\n"
    "  w = exp(-(F_i - F_j)^2 / sigma_i^2) * exp(-d^2 / sigma_x^2).\n"
    "Parts of the graph under 1% of its volume (lone pixels, islands of a masked map) do not\n"
    "get a segment of their own: they join the nearest segment.\n"
    "Writes LABELS.png (segments in colour, boundaries dark, left-out pixels black) and\n"
    "LABELS.csv (one label per pixel, -1 for left out). The report has ncut_value,\n"
    "segment_sizes, eigen_method, eigen_residual, edges, peak_memory_bytes and timings_s\n"
    "(affinity, eigen, discretize, refine, total).\n";

const char* const kIgmHelp =
    "usage: vistf igm-histogram FILE -o HIST.npy [--bins IxG] [--png HIST.png] [--report FILE.json]\n"
    "\n"
    "The IGM histogram of a volume: log(1 + voxel count) over intensity (columns, quantised over\n"
    "the volume's range) x gradient magnitude (rows, over [0, robust maximum]). Default 256x256.\n"
    "--png draws it as auto-tf's _histogram.png does (dark where many voxels fall, gradient\n"
    "upwards, axes with values), without the colour segments.\n";

// VmHWM of /proc/self/status: getrusage's ru_maxrss keeps the high-water mark of the process
// image before exec, i.e. of a large parent (a Python bench) that launched vistf.
std::size_t process_peak_rss_bytes() {
    std::ifstream status("/proc/self/status");
    for (std::string line; std::getline(status, line);)
        if (line.rfind("VmHWM:", 0) == 0) return static_cast<std::size_t>(std::stoull(line.substr(6))) * 1024;  // kB
    return 0;
}

}  // namespace

int cmd_ncut(std::vector<std::string> argv, const GlobalOptions& global) {
    ArgParser args("ncut", std::move(argv));
    if (args.flag("--help")) {
        std::fputs(kNcutHelp, stdout);
        return 0;
    }
    Report report("ncut", args.value("--report"));
    NcutParams p;
    if (const auto k = args.integer("--k", 1, 100000)) p.k = static_cast<int>(*k);
    if (const auto r = args.number("--radius", 1e-6, 20)) p.radius = *r;
    if (const auto s = args.number("--sigma-i", 1e-12, 1e12)) p.sigma_i = *s;
    if (const auto s = args.number("--sigma-x", 1e-12, 1e12)) p.sigma_x = *s;
    if (const auto s = args.integer("--seed", 0, 0xffffffffll)) p.seed = static_cast<std::uint32_t>(*s);
    if (const auto m = args.value("--method")) p.method = parse_ncut_method(*m);
    if (const auto m = args.value("--eigen-method")) p.eigen_method = parse_eigen_method(*m);
    if (const auto t = args.number("--tolerance", 1e-12, 0.1)) p.tolerance = *t;
    if (const auto r = args.integer("--restarts", 1, 1000)) p.restarts = static_cast<int>(*r);
    if (args.flag("--no-refine")) p.refine = false;
    const auto mask_path = args.value("--mask");
    const auto out = args.value("-o");
    const auto overlay = args.value("--overlay");
    const auto files = args.positionals();
    args.finish();
    if (files.size() != 1) throw UsageError("ncut takes exactly one MAP (see vistf ncut --help)");
    if (!out) throw UsageError("ncut needs -o LABELS.png");
    check_outputs({{"-o", out, {".png"}}, {"--overlay", overlay, {".png"}}}, {files[0]});
    const std::filesystem::path out_png(*out);
    std::error_code ec;

    const auto csv = ncut_labels_csv(out_png);
    for (const auto& o : {out_png, csv})
        for (const std::string& input : {files[0], mask_path.value_or("")})
            if (!input.empty() && std::filesystem::exists(o, ec) && std::filesystem::equivalent(o, input, ec))
                throw UsageError("-o " + out_png.string() + " would overwrite the input " + input + " (labels go to " + csv.string() + ")");
    const io::Map2D map = io::read_map(files[0]);
    const std::optional<io::Map2D> mask = mask_path ? std::optional<io::Map2D>(io::read_map(*mask_path)) : std::nullopt;
    const NcutInput in = ncut_input(map, mask ? &*mask : nullptr, mask_path.value_or(""));
    report.stage("read");
    if (!global.quiet) std::fprintf(stderr, "ncut: %d x %d map, k = %d\n", map.width, map.height, p.k);
    const NcutResult res = normalized_cut(in, p, *global.progress);
    report.stage("segment");
    write_png(out_png, static_cast<std::uint32_t>(map.width), static_cast<std::uint32_t>(map.height), ncut_label_rgba(map.width, map.height, res.labels));
    io::write_label_csv(csv, map.width, map.height, res.labels);
    if (overlay) write_png(*overlay, static_cast<std::uint32_t>(map.width), static_cast<std::uint32_t>(map.height), ncut_overlay_rgba(map, res.labels));
    tell(global, "wrote %s and %s: %zu segments, Ncut %.6g (eigen %.3f s by %s, discretize %.3f s, refine %.3f s)\n", out_png.c_str(),
         csv.c_str(), res.segment_sizes.size(), res.ncut_value, res.timings_s.eigen, eigen_method_name(res.eigen_method),
         res.timings_s.discretize, res.timings_s.refine);

    auto& j = report.json();
    j["input"] = files[0];
    j["size"] = {map.width, map.height};
    j["k"] = p.k;
    j["method"] = p.method == NcutParams::Method::multiclass ? "multiclass" : "recursive";
    j["radius"] = p.radius;
    j["sigma_i"] = res.sigma_i;
    j["sigma_x"] = res.sigma_x;
    j["seed"] = p.seed;
    j["ncut_value"] = res.ncut_value;
    j["segment_sizes"] = res.segment_sizes;
    j["eigenvalues"] = res.eigenvalues;
    j["eigen_iterations"] = res.eigen_iterations;
    j["eigen_method"] = p.method == NcutParams::Method::recursive ? "per split (automatic)"
                        : p.k > 1                                  ? eigen_method_name(res.eigen_method)
                                                                   : "none";
    j["eigen_matvecs"] = res.eigen_matvecs;
    j["eigen_residual"] = res.eigen_residual;
    j["eigen_tolerance"] = p.tolerance;
    j["filter_degree"] = res.filter_degree;
    j["predicted_factor_nonzeros"] = res.predicted_factor_nonzeros;
    if (!res.eigen_note.empty()) j["eigen_note"] = res.eigen_note;
    j["separated_parts"] = res.separated_parts;
    j["detached_pixels"] = res.detached_pixels;
    j["edges"] = res.edges;
    j["graph_bytes"] = res.graph_bytes;
    j["peak_memory_bytes"] = res.peak_memory_bytes;  // the graph and the solver's working memory
    j["process_peak_rss_bytes"] = process_peak_rss_bytes();  // the whole command, as the OS saw it
    j["restarts"] = res.restarts;
    j["ncut_before_refine"] = res.ncut_before_refine;
    j["refine_moves"] = res.refine_moves;
    j["refine_group_moves"] = res.refine_group_moves;
    j["refine_passes"] = res.refine_passes;
    j["invalid_pixels"] = res.invalid_pixels;
    j["outputs"] = {out_png.string(), csv.string()};
    if (overlay) j["outputs"].push_back(*overlay);
    report.write();
    // The algorithm's own stage times (the report's stage clock measured read + segment).
    nlohmann::json t = {{"affinity", res.timings_s.affinity}, {"eigen", res.timings_s.eigen},
                        {"discretize", res.timings_s.discretize}, {"refine", res.timings_s.refine}, {"total", res.timings_s.total}};
    if (j.contains("timings_s")) {
        t["read"] = j["timings_s"]["read"];
        t["command_total"] = j["timings_s"]["total"];
    }
    j["timings_s"] = t;
    report.write_again();
    return 0;
}

int cmd_igm_histogram(std::vector<std::string> argv, const GlobalOptions& global) {
    ArgParser args("igm-histogram", std::move(argv));
    if (args.flag("--help")) {
        std::fputs(kIgmHelp, stdout);
        std::fputs(kVolumeOptionsHelp, stdout);
        return 0;
    }
    Report report("igm-histogram", args.value("--report"));
    int bi = 256, bg = 256;
    if (const auto b = args.value("--bins")) {
        const auto ig = parse_extent(*b, 2, "--bins", 1, 4096, "IxG");
        bi = static_cast<int>(ig[0]);
        bg = static_cast<int>(ig[1]);
    }
    const auto out = args.value("-o");
    const auto png = args.value("--png");
    const io::ReadOptions ro = parse_volume_options(args, global);
    const auto files = args.positionals();
    args.finish();
    if (files.size() != 1 || !out) throw UsageError("usage: vistf igm-histogram FILE -o HIST.npy (see --help)");
    check_outputs({{"-o", out, {".npy"}}, {"--png", png, {".png"}}}, {files[0]});
    const Volume v = io::read_volume(files[0], ro);
    warn(v.warnings, report.json());  // what the reader repaired or chose (a 4-D file's frame, a slice gap)
    report.json()["frame"] = v.frame;  // of a 4-D file; frames: how many it holds
    report.json()["frames"] = v.frames;
    report.stage("read");
    global.progress->report("igm histogram", 0);
    const IgmHistogram h = igm_histogram(v, bi, bg);
    global.progress->report("igm histogram", 1);
    const io::Map2D m = log_map(h);
    report.stage("histogram");
    io::write_npy(*out, m);
    if (png) write_png(*png, histogram_picture(h, nullptr, bi <= 256 && bg <= 256 ? 2 : 1));  // auto-tf's _histogram.png, without segments
    tell(global, "wrote %s (%d x %d, log scale)\n", out->c_str(), bi, bg);
    auto& j = report.json();
    j["input"] = files[0];
    j["bins"] = {bi, bg};
    j["intensity_range"] = {h.intensity_range.min, h.intensity_range.max};
    j["gradient_max"] = h.gradient_max;
    j["outputs"] = {*out};
    if (png) j["outputs"].push_back(*png);
    report.write();
    return 0;
}

}  // namespace vistf::cli
