// `vistf cluster FILE -o SESSION.json`: the multidimensional TF by two-level clustering
// (features, SOM, U-matrix cut, assignment, overview), and `vistf structures SESSION.json`:
// showing, editing, saving and fusing its clusters. Both call compute/cluster.
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "compute/cluster/cluster_images.hpp"
#include "compute/cluster/cluster_outputs.hpp"
#include "compute/cluster/label_agreement.hpp"
#include "compute/cluster/overview.hpp"
#include "compute/cluster/session.hpp"
#include "compute/cluster/structures.hpp"
#include "compute/cluster/two_level.hpp"
#include "engine/io/volume_reader.hpp"
#include "engine/render/image_io.hpp"
#include "engine/render/pictures_beside.hpp"
#include "engine/render/plot.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"
#include "ui/cli/arg_parser.hpp"
#include "ui/cli/commands.hpp"
#include "ui/cli/report.hpp"
#include "ui/cli/view_options.hpp"
#include "ui/cli/volume_options.hpp"

namespace vistf::cli {

namespace {

const char* const kClusterHelp =
    "usage: vistf cluster FILE -o SESSION.json [options] [--report FILE.json]\n"
    "\n"
    "Multidimensional TF by two-level clustering (Wang, Chapter 4): background removal, voxel\n"
    "features, a self-organizing map over a sample of the voxels, a normalized cut of its\n"
    "U-matrix into clusters, each voxel assigned to the nearest cluster centre, and an automatic\n"
    "overview rendering. SESSION.json (with SESSION.som.bin and SESSION.ids.bin) is what\n"
    "`vistf structures` reopens without retraining.\n"
    "  --features LIST        of int,gmag,d2,mean,std,entropy,skew,kurt (default all eight):\n"
    "                         intensity, gradient magnitude, second derivative along the gradient,\n"
    "                         and the neighbourhood histogram's mean, standard deviation, entropy,\n"
    "                         skewness and kurtosis\n"
    "  --neighbourhood N      side of the neighbourhood cube, odd 3..15 (default 5)\n"
    "  --entropy-bins B       histogram bins for the entropy, 2..64 (default 32)\n"
    "  --normalization zscore|minmax   feature scaling before the SOM (default zscore)\n"
    "  --background-threshold T   voxels below T connected to the border are background\n"
    "                         (default: Otsu's threshold); --no-background-removal keeps all\n"
    "  --som M                map of M x M neurons, 2..1024 (default 256)\n"
    "  --epochs E             training epochs (default 10)\n"
    "  --sample F             fraction of the non-background voxels that trains the map\n"
    "                         (default 0.01, at least 20000 voxels or all of them)\n"
    "  --mode batch|online    Kohonen's batch map (default; BMUs on the GPU) or the online SOM\n"
    "                         of the thesis, one sample at a time (slow: on a GPU in one\n"
    "                         workgroup, on a CPU device such as lavapipe on the host)\n"
    "  --init pca|random      initial map: the sample's two principal axes (default) or seeded samples\n"
    "  --clusters K           clusters cut from the U-matrix, 1..256 (default 35)\n"
    "  --second-level umatrix|umatrix-hits   cut the whole U-matrix (the thesis, default) or\n"
    "                         only the neurons some training voxel chose (the rest join the nearest)\n"
    "  --refine-centres N     at most N Lloyd steps on the hit-weighted neurons move the clusters'\n"
    "                         centres (eq. 4.9) to the means of the neurons nearest them (default\n"
    "                         200; 0: the thesis's centres as they are)\n"
    "  --alpha A              overview opacity alpha x N(int x gmag) + beta: A in [0, 0.5] (default 0.5)\n"
    "  --beta B               B in [0, 0.1] (default 0.01)\n"
    "  --labels FILE          a label volume on the same grid (any format with a header): purity\n"
    "                         and adjusted Rand index of the clusters over its labelled (non-zero),\n"
    "                         non-background voxels\n"
    "  --overview OUT.png     the overview rendering (every cluster in its overview style)\n"
    "  --overview STYLE       the overview's opacities: visibility (default) moves eq. 4.11's by\n"
    "                         Newton on D_JS until each cluster gets its share of the visibility\n"
    "                         (as auto-tf does per bin), so that inner structures are not hidden\n"
    "                         behind the outer ones; eq411 keeps the thesis's alpha N(int gmag) + beta.\n"
    "                         Give both forms to choose the style and write the picture\n"
    "  --importance I         each cluster's share of the visibility: uniform (default) over the\n"
    "                         clusters above --size-floor, size (in proportion to their voxels), or\n"
    "                         FILE, a JSON array of one weight per cluster in id order\n"
    "  --size-floor F         clusters under F of the clustered voxels get no share, [0, 1)\n"
    "                         (default 0.002)\n"
    "  --size WxH             of the overview, default 512x512\n"
    "  --view V | --azimuth A --elevation E   its camera, as in `vistf render` (default 30, 20)\n"
    "  --up AXIS, --flip AXIS  how the grid faces the camera, as in `vistf render`\n"
    "  --seed N               seed of the sample, the initial map and the cut (default 0)\n"
    "Writes SESSION_umatrix.png (U-matrix, ridges hot, cluster boundaries dark), SESSION_som.png\n"
    "(the map in its clusters' colours), both numbered with the ids --show takes,\n"
    "SESSION_legend.png (per id: colour, voxels, mean intensity and gradient) and\n"
    "SESSION_som_convergence.png (quantisation error per epoch). The report has\n"
    "nonbackground_voxels, quantization_error, topographic_error, clusters (size, mean intensity\n"
    "and gradient), purity and adjusted_rand with --labels, legend (the legend sheet's path) and\n"
    "timings_s (region_growing, features, som, ncut, assignment, overview, total). Each cluster\n"
    "also has its overview opacity and visibility_share (its fraction of the overview's visibility),\n"
    "and overview has the style, the importance and D_JS before and after.\n";

const char* const kStructuresHelp =
    "usage: vistf structures SESSION.json -o OUT.png [options] [--report FILE.json]\n"
    "\n"
    "Renders clusters of a session made by `vistf cluster`; edits, saves and fuses structures.\n"
    "Without --show or --fuse every cluster is shown in its overview colour and opacity.\n"
    "  --show 3,4,7           clusters to show (ids as in the session, 1..K)\n"
    "  --color R,G,B          one colour in [0, 1] for the shown clusters (default: their own)\n"
    "  --opacity O            one opacity in [0, 1] for them (default: their own)\n"
    "  --weight C=VALUE       set cluster C's weight (> 0, default 1) against the clusters of\n"
    "  --with 3,4             (required with --weight): raising it draws their voxels to C,\n"
    "                         lowering it sends C's voxels to the nearest of them (Algorithm 1);\n"
    "                         prints the voxels each cluster gained or lost, and the picture shows\n"
    "                         the edit: without --show or --fuse only C and the --with clusters,\n"
    "                         and the voxels that moved in white\n"
    "  --no-highlight         render a weight edit's picture as without one (moved voxels not marked)\n"
    "  --save-structure NAME  save the shown clusters with that colour and opacity as NAME\n"
    "  --fuse A,B             also show the saved structures A and B, each in its own style\n"
    "  --list                 print the clusters and structures of the session\n"
    "  --size WxH             image size, default 512x512\n"
    "  --view V | --azimuth A --elevation E   the camera, as in `vistf render` (default 30, 20)\n"
    "  --up AXIS, --flip AXIS  how the grid faces the camera, as in `vistf render`\n"
    "A weight edit or a saved structure is written back to SESSION.json (atomically). The volume\n"
    "is read again from the path the session names.\n";

nlohmann::json cluster_table(const ClusterSession& s) {
    auto list = nlohmann::json::array();
    for (int i = 0; i < s.centres.k; ++i)
        list.push_back({{"id", i + 1}, {"size", s.clusters[i].voxels}, {"mean_intensity", s.clusters[i].mean_intensity},
                        {"mean_gradient", s.clusters[i].mean_gradient}, {"weight", s.centres.weights[i]}});
    return list;
}

}  // namespace

int cmd_cluster(std::vector<std::string> argv, const GlobalOptions& global) {
    ArgParser args("cluster", std::move(argv));
    if (args.flag("--help")) {
        std::fputs(kClusterHelp, stdout);
        std::fputs(kVolumeOptionsHelp, stdout);
        return 0;
    }
    Report report("cluster", args.value("--report"));
    ClusterParams p;
    if (const auto f = args.value("--features")) p.features.features = parse_features(*f);
    if (const auto n = args.integer("--neighbourhood", 3, 15)) p.features.neighbourhood = static_cast<int>(*n);
    if (const auto b = args.integer("--entropy-bins", 2, 64)) p.features.entropy_bins = static_cast<int>(*b);
    if (const auto n = args.value("--normalization")) p.normalization = *n;
    if (const auto t = args.number("--background-threshold", -1e30, 1e30)) p.background.threshold = *t;
    if (args.flag("--no-background-removal")) p.background.enabled = false;
    if (const auto m = args.integer("--som", 2, 1024)) p.som.size = static_cast<int>(*m);
    if (const auto e = args.integer("--epochs", 1, 1000)) p.som.epochs = static_cast<int>(*e);
    if (const auto f = args.number("--sample", 1e-6, 1)) p.sample_fraction = *f;
    if (const auto m = args.value("--mode")) p.som.mode = parse_som_mode(*m);
    if (const auto i = args.value("--init")) p.som.init = parse_som_init(*i);
    if (const auto k = args.integer("--clusters", 1, kMaxClusters)) p.clusters = static_cast<int>(*k);
    if (const auto n = args.integer("--refine-centres", 0, 10000)) p.centre_refinement = static_cast<int>(*n);
    if (const auto l = args.value("--second-level")) p.second_level = parse_second_level(*l);
    if (const auto s = args.integer("--seed", 0, 0xffffffffll)) p.seed = static_cast<std::uint32_t>(*s);
    if (const auto a = args.number("--alpha", 0, 0.5)) p.overview.alpha = *a;
    if (const auto b = args.number("--beta", 0, 0.1)) p.overview.beta = *b;
    const auto labels_file = args.value("--labels");
    const auto out = args.value("-o");
    std::optional<std::string> overview_out;
    for (const auto& v : args.values("--overview")) {  // a style word or the picture's path
        if (const auto style = parse_overview_style(v)) p.overview.style = *style;
        else if (overview_out) throw UsageError("--overview takes one picture (OUT.png) and one style (visibility or eq411); got two pictures");
        else overview_out = v;
    }
    const auto importance = args.value("--importance");
    if (importance) set_importance(p.overview.balance, *importance);
    if (const auto f = args.number("--size-floor", 0, 0.999999)) p.overview.balance.size_floor = *f;
    const auto size = size_option(args);
    CameraSpec camera = camera_options(args);
    const ViewFrameOptions frame_opts = frame_options(args);
    const io::ReadOptions ro = parse_volume_options(args, global);
    const auto files = args.positionals();
    args.finish();
    if (files.size() != 1) throw UsageError("cluster takes exactly one FILE (see vistf cluster --help)");
    if (!out) throw UsageError("cluster needs -o SESSION.json");
    validate(p);
    std::vector<std::string> inputs{files[0]};
    if (labels_file) inputs.push_back(*labels_file);
    check_outputs({{"-o", out, {".json"}}, {"--overview", overview_out, {".png"}}}, inputs);

    const Volume volume = io::read_volume(files[0], ro);
    warn(volume.warnings, report.json());  // what the reader repaired or chose (a 4-D file's frame, a slice gap)
    camera.frame = view_frame(volume.patient_axes, frame_opts);
    report.json()["frame"] = volume.frame;  // of a 4-D file; frames: how many it holds
    report.json()["frames"] = volume.frames;
    std::optional<Volume> labels;
    if (labels_file) {
        io::ReadOptions lo;  // a label file has its own header; the raw layout options are the volume's
        lo.progress = ro.progress;
        labels = io::read_volume(*labels_file, lo);
        check_label_grid(volume, files[0], *labels, *labels_file);
    }
    report.stage("read");
    gpu::Context ctx = make_context(global);
    p.som.backend = resolve_backend(global.backend);
    const ClusterResult r = run_clustering(ctx, volume, p, *global.progress);
    report.json()["clusters_requested"] = p.clusters;
    warn(clustering_warnings(r, p), report.json());
    report.stages({{"region_growing", r.timings_s.region_growing},
                   {"features", r.timings_s.features},
                   {"som", r.timings_s.som},
                   {"ncut", r.timings_s.ncut},
                   {"assignment", r.timings_s.assignment},
                   {"overview", r.timings_s.overview}});
    // Scored before anything is written: labels with nothing to score are refused whole.
    const std::optional<LabelAgreement> agreement = labels ? std::optional(label_agreement(r.ids, *labels, *labels_file)) : std::nullopt;

    const std::vector<ClusterStyle>& styles = r.overview;
    const ClusterSession session = make_session(r, p, files[0], volume.dims, styles);
    const std::filesystem::path session_path(*out);
    std::vector<std::string> written;
    save_session(session_path, session);
    written.insert(written.end(), {session_path.string(), session_som_path(session_path).string(), session_ids_path(session_path).string()});
    const auto legend_path = beside(session_path, "_legend.png");
    for (const auto& path : write_pictures_beside(session_path, session_pictures(r, p.som.size, session_path.filename().string()))) written.push_back(path);
    if (overview_out) {
        write_png(*overview_out, render_label_view(ctx, volume, [&](double step) { return cluster_label_hook(r.ids, styles, step); }, size, camera));
        written.push_back(*overview_out);
        report.stage("overview");
    }
    for (const auto& w : written) tell(global, "wrote %s\n", w.c_str());

    auto& j = report.json();
    j["input"] = files[0];
    j["device"] = ctx.device_name();
    j["outputs"] = written;
    j["legend"] = legend_path.string();
    j["background_rule"] = r.background.rule;
    j["background_threshold"] = r.background.rule == "none" ? nlohmann::json(nullptr) : nlohmann::json(r.background.threshold);
    j["nonbackground_voxels"] = r.background.foreground_voxels;
    std::vector<std::string> names;
    for (const auto f : p.features.features) names.push_back(feature_name(f));
    j["features"] = names;
    j["som_size"] = p.som.size;
    j["som_mode"] = som_mode_name(p.som.mode);
    if (p.som.mode == SomParams::Mode::online) j["som_online_on_device"] = r.training.online_on_device;
    j["backend"] = backend_name(r.training.backend);  // what ran the SOM's kernels
    j["epochs"] = p.som.epochs;
    j["samples"] = r.training.samples;
    j["quantization_error"] = r.training.quantization_error;
    j["topographic_error"] = r.training.topographic_error;
    j["quantization_per_epoch"] = r.training.quantization_per_epoch;
    j["hits"] = r.training.hits;
    j["som_bmu_seconds"] = r.training.bmu_seconds_per_search;
    j["som_update_seconds"] = r.training.update_seconds;
    j["som_patches_searched"] = r.training.patches_searched_per_epoch;
    j["ncut_value"] = r.ncut.ncut_value;
    j["second_level"] = second_level_name(p.second_level);
    j["centre_refinement_iterations"] = r.refinement_iterations;
    j["clusters"] = cluster_table(session);
    const ClusterVisibilityResult& shown = r.overview_visibility;
    for (std::size_t i = 0; i < j["clusters"].size(); ++i) {
        j["clusters"][i]["opacity"] = styles[i].opacity;
        j["clusters"][i]["visibility_share"] = shown.share_after[i];
    }
    j["overview"] = {{"style", name_of(p.overview.style)},
                     {"importance", importance.value_or("uniform")},
                     {"size_floor", p.overview.balance.size_floor},
                     {"js_divergence_before", shown.js_before()},
                     {"js_divergence_after", shown.js_after()},
                     {"js_divergence", shown.js_divergence},
                     {"clusters_above_1_percent", shown.clusters_seen(0.01)}};
    j["seed"] = p.seed;
    if (agreement) {
        const LabelAgreement& a = *agreement;
        j["purity"] = a.purity;
        j["adjusted_rand"] = a.adjusted_rand;
        j["scored_voxels"] = a.scored_voxels;
        tell(global, "purity %.4f, adjusted Rand %.4f over %zu labelled voxels\n", a.purity, a.adjusted_rand, a.scored_voxels);
    }
    report.write();
    return 0;
}

int cmd_structures(std::vector<std::string> argv, const GlobalOptions& global) {
    ArgParser args("structures", std::move(argv));
    if (args.flag("--help")) {
        std::fputs(kStructuresHelp, stdout);
        return 0;
    }
    Report report("structures", args.value("--report"));
    StructureRequest req;
    if (const auto s = args.value("--show")) req.show = cluster_indices(parse_cluster_ids(*s, "show"), "show");
    if (const auto c = args.value("--color")) req.rgb = parse_structure_colour(*c);
    if (const auto o = args.number("--opacity", 0, 1)) req.opacity = static_cast<float>(*o);
    const auto weight = args.value("--weight");
    const auto with = args.value("--with");
    req.weight = weight_edit(weight ? std::optional(parse_weight_option(*weight)) : std::nullopt,
                             with ? std::optional(parse_cluster_ids(*with, "with")) : std::nullopt);
    if (const auto f = args.value("--fuse"))
        for (const auto& name : text::split(*f, ",")) req.fuse.emplace_back(name);
    req.save_as = args.value("--save-structure");
    req.highlight_edit = !args.flag("--no-highlight");
    const bool list = args.flag("--list");
    const auto out = args.value("-o");
    const auto size = size_option(args);
    CameraSpec camera = camera_options(args);
    const ViewFrameOptions frame_opts = frame_options(args);
    const io::ReadOptions ro = parse_volume_options(args, global);
    const auto files = args.positionals();
    args.finish();
    if (files.size() != 1) throw UsageError("structures takes exactly one SESSION.json (see vistf structures --help)");
    if (!out && !list) throw UsageError("structures needs -o OUT.png (or --list)");
    check_outputs({{"-o", out, {".png"}}}, {files[0]});

    ClusterSession session = load_session(files[0]);
    report.stage("load");
    if (list) {
        std::printf("%d clusters over %zu non-background voxels\n", session.centres.k, session.nonbackground_voxels);
        for (int i = 0; i < session.centres.k; ++i)
            std::printf("  %3d  %9zu voxels  intensity %10.2f  gradient %9.3f  weight %.3g\n", i + 1, session.clusters[i].voxels,
                        session.clusters[i].mean_intensity, session.clusters[i].mean_gradient, session.centres.weights[i]);
        for (const auto& st : session.structures) {
            std::string ids;
            for (const int c : st.clusters) ids += (ids.empty() ? "" : ",") + std::to_string(c + 1);
            std::printf("  structure \"%s\": clusters %s, colour %.2f,%.2f,%.2f, opacity %.3f\n", st.name.c_str(), ids.c_str(), st.rgb[0], st.rgb[1],
                        st.rgb[2], st.opacity);
        }
        if (!out) return 0;
    }
    const Volume volume = io::read_volume(session_volume_path(session, files[0]), ro);
    warn(volume.warnings, report.json());  // what the reader repaired or chose (a 4-D file's frame, a slice gap)
    camera.frame = view_frame(volume.patient_axes, frame_opts);
    report.json()["frame"] = volume.frame;  // of a 4-D file; frames: how many it holds
    report.json()["frames"] = volume.frames;
    report.stage("read");
    gpu::Context ctx = make_context(global);
    const StructureOutcome outcome = apply_structures(ctx, volume, session, req, *global.progress);
    report.stage("edit");
    auto moved_by_cluster = nlohmann::json::array();
    if (req.weight) {
        // The edit's outcome is what the command is for: printed like --list, also with --quiet.
        std::printf("cluster %d's weight is now %g: %zu voxels moved\n", req.weight->cluster + 1, static_cast<double>(req.weight->weight), outcome.moved_voxels);
        for (const int i : outcome.edited_clusters) {
            std::printf("  cluster %3d: %9zu -> %9zu voxels (gained %zu, lost %zu)\n", i + 1, outcome.voxels_before[i], outcome.voxels_after[i],
                        outcome.voxels_gained[i], outcome.voxels_lost[i]);
            moved_by_cluster.push_back({{"id", i + 1}, {"voxels_before", outcome.voxels_before[i]}, {"voxels_after", outcome.voxels_after[i]},
                                        {"gained", outcome.voxels_gained[i]}, {"lost", outcome.voxels_lost[i]}});
        }
    }
    if (outcome.session_changed) {
        save_session(files[0], session);
        tell(global, "updated %s\n", files[0].c_str());
    }
    global.progress->report("render", 0);
    write_png(*out, render_label_view(ctx, volume, [&](double step) { return structure_label_hook(session, outcome, step); }, size, camera));
    global.progress->report("render", 1);
    tell(global, "wrote %s\n", out->c_str());
    report.stage("render");
    auto& j = report.json();
    j["session"] = files[0];
    j["input"] = session.input;
    j["device"] = ctx.device_name();
    j["moved_voxels"] = outcome.moved_voxels;
    j["moved_by_cluster"] = moved_by_cluster;  // the edited clusters: voxels before and after, gained, lost
    j["moved_voxels_highlighted"] = outcome.highlight_moved && !outcome.moved.empty();
    std::vector<int> shown;
    for (const int c : outcome.shown_clusters) shown.push_back(c + 1);
    j["shown_clusters"] = shown;
    j["clusters"] = cluster_table(session);
    j["structures"] = nlohmann::json::array();
    for (const auto& st : session.structures) j["structures"].push_back(st.name);
    j["output"] = *out;
    j["outputs"] = {*out};
    if (outcome.session_changed) j["outputs"].push_back(files[0]);
    j["view_frame"] = camera.frame.convention;
    report.write();
    return 0;
}

}  // namespace vistf::cli
