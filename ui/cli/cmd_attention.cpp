// `vistf attention fixmap|aoi|rank|saliency|score`: where people looked at renderings, how
// much of it fell on the areas that matter, and how well a saliency model predicts it.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "compute/attention/aoi.hpp"
#include "compute/attention/attention_pictures.hpp"
#include "compute/attention/attention_score.hpp"
#include "compute/attention/ranking.hpp"
#include "compute/attention/fixation_map.hpp"
#include "compute/attention/image_files.hpp"
#include "compute/attention/itti_koch.hpp"
#include "compute/attention/saliency_metrics.hpp"
#include "compute/attention/saliency_scores.hpp"
#include "engine/util/atomic_file.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/sibling_path.hpp"
#include "engine/util/text.hpp"
#include "ui/cli/arg_parser.hpp"
#include "ui/cli/attention_inputs.hpp"
#include "ui/cli/commands.hpp"
#include "ui/cli/report.hpp"

namespace vistf::cli {

namespace {

using attention::Map;

const char* const kAttentionHelp =
    "usage: vistf attention SUBCOMMAND [options] [--report FILE.json]\n"
    "\n"
    "  fixmap    --fixations F... --image STIM.png -o MAP.png [--overlay OVER.png]\n"
    "            the fixation map (MIT benchmark: per-participant binary maps summed, Gaussian\n"
    "            low-pass at --cutoff cycles per image, min-max to [0, 1]) as a 16-bit PNG\n"
    "  aoi       (--map MAP.png | --fixations F... --image STIM.png) --aoi AOI.json\n"
    "            attention percentage ap per area of interest (eq. 6.1) and quality Q (eq. 6.2)\n"
    "  rank      --fixations F... --images A.png B.png ... --aoi AOI.json [--csv T.csv]\n"
    "            [--markdown T.md] [--overlays DIR]   ranks visualisations of one dataset by Q\n"
    "  saliency  --image STIM.png [--model itti] -o SAL.png [--overlay OVER.png] [--conspicuity]\n"
    "            Itti-Koch-Niebur saliency\n"
    "  score     --saliency SAL.png --fixations F... [--image STIM.png] [--metrics all|LIST]\n"
    "            saliency-benchmark metrics against the fixations\n"
    "\n"
    "`vistf attention SUBCOMMAND --help` says more. Every --report has fixations_read,\n"
    "fixations_used and fixations_dropped (with per_trial, dropped_by_reason, and per_eye when the\n"
    "files record eyes); aoi and rank give Q as \"q\" (and \"Q\", its old name).\n";

const char* const kAoiFormatHelp =
    "AOI.json: {\"aois\": [{\"name\": \"tumour\", \"importance\": 2, \"circle\": [cx, cy, r]},\n"
    "  {\"name\": \"vessel\", \"polygon\": [[x, y], ...]}, {\"name\": \"bone\", \"mask\": \"bone.png\"}]}\n"
    "in stimulus pixels, origin at the top-left corner; masks (non-zero = inside) relative to the\n"
    "JSON file. --aoi MASK.png is a single AOI. ap_i = 100 x (fixation map summed over AOI i) /\n"
    "(summed over the stimulus);\n"
    "Q = sum_i importance_i x ap_i / 100.\n";

std::string file_name(const std::string& s) { return std::filesystem::path(s).filename().string(); }

void add_fixation_fields(nlohmann::json& j, const attention::SelectedFixations& sel, const std::vector<io::GazeRecording>& recs) {
    j.update(fixation_report(sel, recs));
}

void no_fixation_fields(nlohmann::json& j) {
    j["fixations_read"] = 0;
    j["fixations_used"] = 0;
    j["fixations_dropped"] = 0;
}

// The attention pipeline on one stimulus, with the readers' warnings and a summary line.
attention::AttentionResult analyse(const FixationInputs& in, const std::string& stimulus, int width, int height, const std::string& aoi_file) {
    attention::AttentionParams p = in.params(stimulus);
    p.aoi_file = aoi_file;
    attention::AttentionResult r = attention::analyse_attention(width, height, p);
    print_warnings(r.recordings);
    print_fixation_summary(r.fixations, stimulus);
    return r;
}

std::string help_of(const char* usage) { return std::string(usage) + "\n" + kFixationOptionsHelp; }

int fixmap(ArgParser& args, Report& report, const GlobalOptions& global) {
    if (args.flag("--help")) {
        std::fputs(help_of("usage: vistf attention fixmap --fixations F... --image STIM.png -o MAP.png [--overlay OVER.png]\n"
                           "  [--overlay-width W] [--binary BIN.png] [--report FILE.json]\n"
                           "Writes the normalised fixation map as a 16-bit grey PNG, optionally the map blended over the\n"
                           "stimulus on a cold-to-hot scale with a colour bar (--overlay-width W shrinks it to W pixels\n"
                           "wide, a thumbnail), and the binary map of fixated pixels.\n").c_str(), stdout);
        return 0;
    }
    FixationInputs in;
    in.parse_options(args);
    const auto image = args.value("--image");
    const auto out = args.value("-o");
    const auto overlay = args.value("--overlay");
    const auto binary = args.value("--binary");
    const auto overlay_width = args.integer("--overlay-width", 16, 100000);
    args.finish();
    in.require_files(args);
    if (overlay_width && !overlay) throw UsageError("--overlay-width applies to --overlay");
    if (!image || !out) throw UsageError("fixmap needs --image STIM.png and -o MAP.png (see vistf attention fixmap --help)");
    std::vector<std::string> inputs = in.files;
    inputs.push_back(*image);
    check_outputs({{"-o", out, {".png"}}, {"--overlay", overlay, {".png"}}, {"--binary", binary, {".png"}}}, inputs);
    const auto stim = attention::read_rgb_image(*image);
    const std::string stimulus = attention::trial_stimulus(in.selection.stimulus, *image);
    const auto r = analyse(in, stimulus, stim.width, stim.height, "");
    const auto& sel = r.fixations;
    const Map& m = r.map;
    report.stage("fixation_map");
    attention::write_grey16_png(*out, m);
    if (overlay)
        attention::write_rgb_png(*overlay, attention::map_overlay(stim, m, "fixations", overlay_width ? std::optional<int>(static_cast<int>(*overlay_width)) : std::nullopt));
    if (binary) attention::write_grey16_png(*binary, attention::binary_fixation_map(sel));
    tell(global, "wrote %s (%d x %d, %zu fixations of %zu participants)\n", out->c_str(), m.width, m.height, sel.total.used, sel.participants.size());
    auto& j = report.json();
    j["image"] = *image;
    j["stimulus"] = stimulus;
    j["weighting"] = attention::fixation_weighting_name(in.weighting);
    j["cutoff_cycles"] = in.cutoff;
    j["fixation_parameters"] = fixation_parameters(in);
    add_fixation_fields(j, sel, r.recordings);
    j["fixated_pixels"] = attention::sum(attention::binary_fixation_map(sel));
    j["outputs"] = {*out};
    if (overlay) j["outputs"].push_back(*overlay);
    if (binary) j["outputs"].push_back(*binary);
    report.write();
    return 0;
}

nlohmann::json quality_json(const attention::AttentionQuality& q) {
    nlohmann::json aois = nlohmann::json::array();
    for (const auto& a : q.aois) aois.push_back({{"name", a.name}, {"importance", a.importance}, {"ap", a.ap}, {"pixels", a.pixels}});
    // "q" is the snake_case name every report uses; "Q" stays for scripts that read it.
    return {{"aois", aois}, {"ap_outside", q.ap_outside}, {"q", q.quality}, {"Q", q.quality}};
}

int aoi(ArgParser& args, Report& report) {
    if (args.flag("--help")) {
        std::fputs(help_of("usage: vistf attention aoi (--map MAP.png | --fixations F... --image STIM.png) --aoi AOI.json\n"
                           "  [--report FILE.json]\n").c_str(), stdout);
        std::fputs(kAoiFormatHelp, stdout);
        return 0;
    }
    FixationInputs in;
    in.parse_options(args);
    const auto map_path = args.value("--map");
    const auto image = args.value("--image");
    const auto aoi_path = args.value("--aoi");
    args.finish();
    if (!aoi_path) throw UsageError("aoi needs --aoi AOI.json (see vistf attention aoi --help)");
    if (static_cast<bool>(map_path) == !in.files.empty()) throw UsageError("aoi takes either --map MAP.png or --fixations F... with --image STIM.png");
    attention::AttentionQuality q;
    auto& j = report.json();
    if (map_path) {
        const auto aois = attention::read_aois(*aoi_path);
        const Map m = attention::read_grey_map(*map_path);
        no_fixation_fields(j);
        j["map"] = *map_path;
        report.stage("read");
        q = attention::attention_quality(m, aois);
    } else {
        if (!image) throw UsageError("aoi with --fixations needs --image STIM.png");
        const auto stim = attention::read_rgb_image(*image);
        const std::string stimulus = attention::trial_stimulus(in.selection.stimulus, *image);
        const auto r = analyse(in, stimulus, stim.width, stim.height, *aoi_path);
        add_fixation_fields(j, r.fixations, r.recordings);
        j["fixation_parameters"] = fixation_parameters(in);
        j["image"] = *image;
        q = *r.quality;
    }
    report.stage("attention");
    for (const auto& a : q.aois) std::printf("%-20s importance %6.3f  ap %7.3f%%  (%zu px)\n", a.name.c_str(), a.importance, a.ap, a.pixels);
    std::printf("%-20s                   ap %7.3f%%\nQ = %.6f\n", "(outside all AOIs)", q.ap_outside, q.quality);
    j["aoi_file"] = *aoi_path;
    j.update(quality_json(q));
    j["outputs"] = nlohmann::json::array();  // the report is all it writes
    report.write();
    return 0;
}

int rank(ArgParser& args, Report& report, const Progress& progress) {
    if (args.flag("--help")) {
        std::fputs(help_of("usage: vistf attention rank --fixations F... --images A.png B.png ... --aoi AOI.json\n"
                           "  [--csv T.csv] [--markdown T.md] [--overlays DIR] [--report FILE.json]\n"
                           "Each image's fixations are the trials that showed it (by file name). Prints the table\n"
                           "(Markdown) and writes it as CSV/Markdown; --overlays writes NAME_attention.png per image.\n").c_str(), stdout);
        std::fputs(kAoiFormatHelp, stdout);
        return 0;
    }
    FixationInputs in;
    in.parse_options(args);
    const auto images = args.list("--images");
    const auto aoi_path = args.value("--aoi");
    const auto csv = args.value("--csv");
    const auto md = args.value("--markdown");
    const auto overlays = args.value("--overlays");
    args.finish();
    in.require_files(args);
    if (images.size() < 1 || !aoi_path) throw UsageError("rank needs --images A.png B.png ... and --aoi AOI.json (see vistf attention rank --help)");
    const attention::RankingParams rp{in.selection, in.stimulus_msg, in.weighting, in.cutoff};
    validate(rp);  // before any file is read
    std::vector<std::string> inputs = in.files;
    inputs.insert(inputs.end(), images.begin(), images.end());
    inputs.push_back(*aoi_path);
    check_outputs({{"--csv", csv, {".csv"}}, {"--markdown", md, {".md"}}}, inputs);
    std::error_code ec;
    if (overlays && !std::filesystem::is_directory(*overlays, ec)) throw UsageError("--overlays: folder " + *overlays + " does not exist");
    const auto aois = attention::read_aois(*aoi_path);
    in.load();
    report.stage("read");
    const attention::Ranking ranked = attention::rank_visualizations(in.recordings, images, aois, rp, progress);
    nlohmann::json per_image = nlohmann::json::array();
    std::size_t read = 0, used = 0;  // every image's selection reads all fixations once
    std::vector<std::string> written;
    for (const auto& im : ranked.images) {
        print_fixation_summary(im.fixations, file_name(im.path));
        nlohmann::json r = fixation_report(im.fixations, in.recordings);
        r.erase("fixation_files");
        r["image"] = im.path;
        per_image.push_back(r);
        read = im.fixations.total.read;
        used += im.fixations.total.used;
    }
    if (overlays)
        for (const auto& [name, picture] : attention::ranked_overlays(ranked, aois)) {
            const auto path = std::filesystem::path(*overlays) / name;
            attention::write_rgb_png(path, picture);
            written.push_back(path.string());
        }
    report.stage("attention");
    const std::vector<attention::RankedVisualization>& rows = ranked.rows;
    const std::string table = attention::ranking_markdown(rows);
    std::fputs(table.c_str(), stdout);
    if (csv) write_file_atomically(*csv, attention::ranking_csv(rows));
    if (md) write_file_atomically(*md, table);
    auto& j = report.json();
    j["fixations_read"] = read;
    j["fixations_used"] = used;
    j["fixations_dropped"] = read - used;  // on none of the ranked images, off the stimulus, or the other eye
    j["per_image"] = per_image;
    j["aoi_file"] = *aoi_path;
    j["fixation_parameters"] = fixation_parameters(in);
    nlohmann::json ranking = nlohmann::json::array();
    for (const auto& r : rows) {
        auto q = quality_json(r.quality);
        q["rank"] = r.rank;
        q["image"] = r.image;
        q["fixations_used"] = r.fixations_used;
        q["participants"] = r.participants;
        ranking.push_back(q);
    }
    j["ranking"] = ranking;
    if (csv) written.push_back(*csv);
    if (md) written.push_back(*md);
    j["outputs"] = written;
    report.write();
    return 0;
}

int saliency(ArgParser& args, Report& report, const GlobalOptions& global) {
    if (args.flag("--help")) {
        std::fputs("usage: vistf attention saliency --image STIM.png [--model itti] -o SAL.png [--overlay OVER.png]\n"
                   "  [--conspicuity] [--map-level L] [--border F] [--blur F] [--report FILE.json]\n"
                   "Itti-Koch-Niebur (1998) saliency as a 16-bit grey PNG of the image's size, in [0, 1].\n"
                   "  --conspicuity   also write SAL_intensity.png, SAL_color.png, SAL_orientation.png\n"
                   "  --map-level L   pyramid level of the conspicuity maps (default 3, 1/8 of the image)\n"
                   "  --border F      border attenuation, fraction of the larger side (default 0.1)\n"
                   "  --blur F        final Gaussian blur sigma, fraction of the larger side (default 0)\n"
                   "  --weights I,C,O channel weights (default 1,1,1)\n"
                   "Centres at levels {2, 3}, surrounds 1 and 2 levels coarser, 4 Gabor orientations.\n",
                   stdout);
        return 0;
    }
    const auto image = args.value("--image");
    const auto model = args.value("--model").value_or("itti");
    const auto out = args.value("-o");
    const auto overlay = args.value("--overlay");
    const bool conspicuity = args.flag("--conspicuity");
    attention::IttiKochParams p;
    if (const auto l = args.integer("--map-level", 0, 8)) p.map_level = static_cast<int>(*l);
    if (const auto b = args.number("--border", 0, 0.49)) p.border_fraction = *b;
    if (const auto b = args.number("--blur", 0, 1)) p.blur_fraction = *b;
    if (const auto w = args.value("--weights")) {
        const auto v = text::parse_doubles(*w, 3);
        if (!v) throw UsageError("--weights must be I,C,O, three numbers, got \"" + *w + "\"");
        p.weight_intensity = (*v)[0];
        p.weight_color = (*v)[1];
        p.weight_orientation = (*v)[2];
    }
    args.finish();
    attention::require_saliency_model(model);
    if (!image || !out) throw UsageError("saliency needs --image STIM.png and -o SAL.png (see vistf attention saliency --help)");
    check_outputs({{"-o", out, {".png"}}, {"--overlay", overlay, {".png"}}}, {*image});
    const auto stim = attention::read_rgb_image(*image);
    report.stage("read");
    const auto maps = attention::itti_koch(stim, p);
    report.stage("saliency");
    attention::write_grey16_png(*out, maps.saliency);
    auto& j = report.json();
    j["outputs"] = {*out};
    if (overlay) {
        attention::write_rgb_png(*overlay, attention::map_overlay(stim, maps.saliency, "saliency"));
        j["outputs"].push_back(*overlay);
    }
    if (conspicuity) {
        for (const auto& [suffix, m] : attention::conspicuity_maps(maps, stim.width, stim.height)) {
            const auto path = beside(*out, suffix);
            attention::write_grey16_png(path, m);
            j["outputs"].push_back(path.string());
        }
    }
    tell(global, "wrote %s (%d x %d, Itti-Koch, maps at level %d)\n", out->c_str(), stim.width, stim.height, p.map_level);
    no_fixation_fields(j);
    j["image"] = *image;
    j["model"] = "itti";
    j["parameters"] = {{"map_level", p.map_level}, {"centre_levels", p.centre_levels}, {"surround_deltas", p.surround_deltas},
                       {"border_fraction", p.border_fraction}, {"blur_fraction", p.blur_fraction},
                       {"weights", {p.weight_intensity, p.weight_color, p.weight_orientation}}};
    report.write();
    return 0;
}

int score(ArgParser& args, Report& report) {
    if (args.flag("--help")) {
        std::fputs(help_of("usage: vistf attention score --saliency SAL.png --fixations F... [--image STIM.png] [--stimulus NAME] [--all-images]\n"
                           "  [--metrics all|LIST] [--fixation-map FC.png] [--baseline B.png] [--seed N] [--splits N]\n"
                           "  [--report FILE.json]\n"
                           "MIT saliency-benchmark metrics: auc_judd (no jitter), auc_judd_jitter, auc_borji, auc_shuffled,\n"
                           "nss, cc, sim, kl, ig. The binary map is the fixated pixels of the given fixations; the\n"
                           "continuous map (cc, sim, kl) is built from them as in fixmap unless --fixation-map is given.\n"
                           "Shuffled AUC draws negatives from the fixations on the other stimuli of the same files;\n"
                           "ig needs --baseline, else the fixation map of those other stimuli is the baseline.\n"
                           "The grid is the --image's size, else the saliency map's. Fixation files that hold several\n"
                           "stimuli need --image or --stimulus (a file name, with its extension), or --all-images to\n"
                           "pool them all (on the --image's grid, when one is given).\n").c_str(), stdout);
        return 0;
    }
    FixationInputs in;
    in.parse_options(args);
    const auto sal_path = args.value("--saliency");
    const auto image = args.value("--image");
    const auto fc_path = args.value("--fixation-map");
    const auto baseline_path = args.value("--baseline");
    const std::string metrics_arg = args.value("--metrics").value_or("all");
    std::uint64_t seed = 1;
    if (const auto s = args.integer("--seed", 0, 0x7fffffffffffffffll)) seed = static_cast<std::uint64_t>(*s);
    int splits = 100;
    if (const auto s = args.integer("--splits", 1, 100000)) splits = static_cast<int>(*s);
    const bool all_images = args.flag("--all-images");
    args.finish();
    in.require_files(args);
    if (!sal_path) throw UsageError("score needs --saliency SAL.png (see vistf attention score --help)");
    attention::ScoreParams p;
    p.metrics = attention::saliency_metric_names(metrics_arg);
    p.selection = in.selection;
    p.all_images = all_images;
    p.weighting = in.weighting;
    p.cutoff_cycles = in.cutoff;
    p.splits = splits;
    p.seed = seed;
    std::vector<std::string> warnings;
    const Map sal = attention::read_saliency_map(*sal_path, warnings);
    warn(warnings, report.json());
    if (image) {
        const auto stim = attention::read_rgb_image(*image);
        p.image_size = {stim.width, stim.height};
        p.image_name = file_name(*image);
    }
    in.load();
    const std::optional<Map> fc = fc_path ? std::optional<Map>(attention::read_grey_map(*fc_path)) : std::nullopt;
    const std::optional<Map> baseline = baseline_path && attention::takes_baseline(p.metrics) ? std::optional<Map>(attention::read_grey_map(*baseline_path)) : std::nullopt;
    report.stage("read");
    const attention::ScoreResult r =
        attention::score_saliency({sal, in.recordings, fc ? &*fc : nullptr, fc_path.value_or(""), baseline ? &*baseline : nullptr}, p);
    print_fixation_summary(r.fixations, r.stimulus);
    const auto& sel = r.fixations;
    const auto& scores = r.scores;
    auto& j = report.json();
    nlohmann::json metrics = nlohmann::json::object(), skipped = nlohmann::json::object();
    for (const auto& [name, value] : scores.metrics) metrics[name] = value;
    for (const auto& [name, why] : scores.skipped) skipped[name] = why;
    if (!scores.ig_baseline.empty()) j["ig_baseline"] = scores.ig_baseline;
    report.stage("metrics");
    for (const auto& [k, v] : metrics.items()) std::printf("%-16s %.6f\n", k.c_str(), v.get<double>());
    for (const auto& [k, v] : skipped.items()) std::printf("%-16s skipped: %s\n", k.c_str(), v.get<std::string>().c_str());
    add_fixation_fields(j, sel, in.recordings);
    j["fixation_parameters"] = fixation_parameters(in);
    j["saliency"] = *sal_path;
    j["stimulus"] = r.stimulus;
    j["grid"] = {r.width, r.height};
    j["fixated_pixels"] = r.fixated_pixels;
    j["fixation_map"] = fc_path ? *fc_path : std::string("built from the fixations");
    j["other_stimuli"] = r.other_stimuli;
    j["seed"] = seed;
    j["splits"] = splits;
    j["metrics"] = metrics;
    if (!skipped.empty()) j["skipped_metrics"] = skipped;
    j["outputs"] = nlohmann::json::array();  // the report is all it writes
    report.write();
    return 0;
}

}  // namespace

int cmd_attention(std::vector<std::string> argv, const GlobalOptions& global) {
    if (argv.empty() || argv[0] == "--help" || argv[0] == "-h") {
        std::fputs(kAttentionHelp, argv.empty() ? stderr : stdout);
        return argv.empty() ? 2 : 0;
    }
    const std::string sub = argv[0];
    argv.erase(argv.begin());
    ArgParser args("attention " + sub, std::move(argv));  // its hints name the whole command
    Report report("attention " + sub, args.value("--report"));
    if (sub == "fixmap") return fixmap(args, report, global);
    if (sub == "aoi") return aoi(args, report);
    if (sub == "rank") return rank(args, report, *global.progress);
    if (sub == "saliency") return saliency(args, report, global);
    if (sub == "score") return score(args, report);
    throw UsageError("unknown attention subcommand \"" + sub + "\" (fixmap, aoi, rank, saliency, score)");
}

}  // namespace vistf::cli
