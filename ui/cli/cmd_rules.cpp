// `vistf rules learn FILE --labels MASK -o RULES.json` and `vistf rules apply FILE --rules
// RULES.json -o TARGET.nii.gz`: the rule-enhanced TF (Wang, Chapter 5). Both call
// compute/rules/rule_tf.hpp.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "compute/rules/rule_labels.hpp"
#include "compute/rules/rule_outputs.hpp"
#include "compute/rules/rule_render.hpp"
#include "compute/rules/rule_tf.hpp"
#include "engine/io/nifti_writer.hpp"
#include "engine/io/volume_reader.hpp"
#include "engine/render/image_io.hpp"
#include "engine/render/pictures_beside.hpp"
#include "engine/tf/interop/foreign_tf.hpp"
#include "engine/tf/presets.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"
#include "ui/cli/arg_parser.hpp"
#include "ui/cli/commands.hpp"
#include "ui/cli/report.hpp"
#include "ui/cli/view_options.hpp"
#include "ui/cli/volume_options.hpp"

namespace vistf::cli {

namespace {

const char* const kRulesHelp =
    "usage: vistf rules learn FILE --labels MASK [--slices 40,60,80] [--axis z] -o RULES.json [options]\n"
    "       vistf rules apply FILE --rules RULES.json -o TARGET.nii.gz [--labels MASK --slices ...]\n"
    "                         [--refine template|thesis|learned] [--k 1.0] [--render OUT.png] [options]\n"
    "\n"
    "Rule-enhanced TF (Wang, Chapter 5). `learn` takes a few labelled slices of the target tissue\n"
    "and selects, by a genetic algorithm, rules on local frequency distributions that pick it out:\n"
    "\"<Intensity: [0.5, 0.6]> and <Frequency: [40%, 50%]> => target\" holds where 40-50% of the\n"
    "voxel's neighbourhood has a normalised intensity in [0.5, 0.6). `apply` counts per voxel the\n"
    "rules it satisfies (n_fs), refines them into one connected target (Algorithm 2) and boosts\n"
    "its opacity: o_e = o_d (1 + k log(n_fs + 1)) (eq. 5.3).\n"
    "\n"
    "labels (both commands):\n"
    "  --labels MASK          a label volume on the same grid (any format with a header), or one\n"
    "                         PNG mask per slice (A.png,B.png: non-zero pixels are target; columns\n"
    "                         and rows are the slice's in-plane axes in volume order, as\n"
    "                         RULES_slices.png shows them)\n"
    "  --slices 40,60,80      the labelled slices (default with a label volume: three through the\n"
    "                         target, at 25%, 50%, 75% of its extent along the axis)\n"
    "  --axis x|y|z           the slices' normal (default z)\n"
    "  --target-label T       target = voxels equal to T (default: every non-zero voxel)\n"
    "learn:\n"
    "  --attributes LIST      of int,gmag,std,size (default all four): intensity, gradient magnitude,\n"
    "                         local standard deviation, feature size; each scaled to [0, 1]\n"
    "  --window N | NxD       local distributions over N x N in the slice and D across (default 11x1)\n"
    "  --value-bins B         n_v, 2..16 (default 10); --frequency-bins F  n_f, 2..32 (default 10)\n"
    "  --std-window AxBxC     the standard deviation's window in x, y, z (default 5x5x3)\n"
    "  --size-steps S         feature size: at most S voxels either way along each line (default 10)\n"
    "  --size-tolerance F     ... through voxels within F x (value range) of the centre (default 0.1)\n"
    "  --population P --crossover C --mutation M --stall G --generations MAX --initial-density D\n"
    "                         the GA (defaults 100, 0.3, 0.1, 30, 1000, 0.5)\n"
    "  --background-threshold T | --no-background-removal   as in `vistf cluster`\n"
    "  --seed N               the GA's seed (default 0)\n"
    "  Then applies the rules to the whole volume and learns the refinement (threshold, 2-D\n"
    "  selection) with the best Dice on the labelled slices, which the template stores.\n"
    "  Writes RULES.json (a template `apply` reuses on other volumes), RULES_slices.png (the\n"
    "  labelled slices, target outlined) and RULES_fitness.png (best and mean fitness per\n"
    "  generation). Report: fitness_curve, best_fitness, selected_rules, candidates, samples,\n"
    "  learning_dice, refinement, timings_s (features, ga, refinement, total).\n"
    "apply:\n"
    "  --rules RULES.json     a template from `learn`\n"
    "  --refine template|thesis|learned  template (the default): the threshold and 2-D selection\n"
    "                         learned with the template, with or without labels; thesis: threshold\n"
    "                         n_fs at round(mean n_fs of the labelled target) and grow the 2-D\n"
    "                         selection greedily (Algorithm 2; without labels, the template's\n"
    "                         mean); learned: learn them again on --labels of this volume. The 3-D\n"
    "                         step keeps the component the labels overlap most, without labels\n"
    "                         the largest.\n"
    "  --max-sel2d N          cap of the 2-D components kept per slice (default 30)\n"
    "  --k K                  enhancement strength, 0..100 (default 1)\n"
    "  --context C            opacity factor outside the target in the enhanced rendering, 0..1\n"
    "                         (default 0.25, so what surrounds the target does not hide it; 1: eq.\n"
    "                         5.3 alone)\n"
    "  --tf TF                o_d: a TF file or preset (default: opacity 0.25 x int x gmag)\n"
    "  --tf-units auto|hu|range  how a preset is fitted to the volume, as in `vistf render`\n"
    "  --render OUT.png       default and enhanced renderings side by side\n"
    "  --size WxH, --view V | --azimuth A --elevation E, --up AXIS, --flip AXIS   as in `vistf render`\n"
    "  Writes TARGET.nii.gz (u8: n_fs inside the refined target, 0 elsewhere, placed as FILE:\n"
    "  its grid, orientation and origin) and\n"
    "  TARGET_refinement.png (one slice: n_fs, thresholded, 2-D selection, 3-D target). With a\n"
    "  label volume the report has dice, precision and recall over all slices, and the same for\n"
    "  the interval baseline; timings_s (evaluation, refinement, render, total). template_fit\n"
    "  says how far this volume's attributes are from the learning volume's (D_JS per attribute)\n"
    "  and the target's share beside the learning share; past the bounds (D_JS 0.05, a factor 2)\n"
    "  a warning says the template fits poorly.\n";

struct LabelOptions {
    std::optional<std::string> labels;
    std::optional<std::string> slices;
    int axis = 2;
    std::optional<double> target_label;
};

LabelOptions label_options(ArgParser& args) {
    LabelOptions o;
    o.labels = args.value("--labels");
    o.slices = args.value("--slices");
    if (const auto a = args.value("--axis")) o.axis = parse_axis(*a);
    o.target_label = args.number("--target-label", -1e30, 1e30);
    if (!o.labels && (o.slices || o.target_label)) throw UsageError("--slices and --target-label go with --labels");
    return o;
}

std::optional<RuleLabels> read_labels(const LabelOptions& o, const Volume& volume, const io::ReadOptions& ro) {
    if (!o.labels) return std::nullopt;
    LabelSource source{.name = *o.labels, .axis = o.axis, .target_label = o.target_label};
    if (o.slices) source.slices = parse_slices(*o.slices);
    std::optional<Volume> mask;
    if (is_png_list(*o.labels)) {
        for (const auto& p : text::split(*o.labels, ",")) source.pngs.emplace_back(std::string(p));
    } else {
        io::ReadOptions lo;  // a label file has its own header; the raw layout options are the volume's
        lo.progress = ro.progress;
        mask = io::read_volume(*o.labels, lo);
        source.mask = &*mask;
    }
    return rule_labels(volume, source);
}

std::vector<std::string> inputs_of(const std::string& file, const LabelOptions& o) {
    std::vector<std::string> in{file};
    if (o.labels)
        for (const auto& p : text::split(*o.labels, ",")) in.emplace_back(std::string(p));
    return in;
}

nlohmann::json agreement_json(const Agreement& a) {
    return {{"dice", a.dice}, {"precision", a.precision}, {"recall", a.recall}, {"predicted_voxels", a.predicted}, {"truth_voxels", a.truth}};
}

nlohmann::json template_fit_json(const TemplateFit& fit) {
    nlohmann::json d = nlohmann::json::object();
    for (const auto& a : fit.attributes) d[attribute_name(a.attribute)] = a.js_divergence;
    return {{"js_divergence", d},
            {"target_share", fit.target_share},
            {"training_target_share", fit.training_target_share},
            {"bounds", {{"js_divergence", kTemplateFitMaxDivergence}, {"share_ratio", kTemplateFitMaxShareRatio}}},
            {"poor", fit.poor}};
}

int rules_learn(std::vector<std::string> argv, const GlobalOptions& global) {
    ArgParser args("rules learn", std::move(argv));
    Report report("rules learn", args.value("--report"));
    const LabelOptions lo = label_options(args);
    RuleLearnParams p;
    if (const auto a = args.value("--attributes")) p.attributes.attributes = parse_attributes(*a);
    if (const auto w = args.value("--window")) {
        const bool two = w->find('x') != std::string::npos;
        const auto v = parse_extent(*w, two ? 2 : 1, "--window", 1, 31, two ? "NxD" : "N");
        p.frequency.window = static_cast<int>(v[0]);
        p.frequency.depth = two ? static_cast<int>(v[1]) : 1;
    }
    if (const auto b = args.integer("--value-bins", 2, 16)) p.frequency.value_bins = static_cast<int>(*b);
    if (const auto b = args.integer("--frequency-bins", 2, 32)) p.frequency.frequency_bins = static_cast<int>(*b);
    if (const auto w = args.value("--std-window")) {
        const auto v = parse_extent(*w, 3, "--std-window", 1, 15, "AxBxC");
        for (int k = 0; k < 3; ++k) p.attributes.std_window[k] = static_cast<int>(v[k]);
    }
    if (const auto s = args.integer("--size-steps", 1, 64)) p.attributes.size_steps = static_cast<int>(*s);
    if (const auto t = args.number("--size-tolerance", 1e-6, 1)) p.attributes.size_tolerance = *t;
    if (const auto v = args.integer("--population", 2, 10000)) p.ga.population = static_cast<int>(*v);
    if (const auto v = args.number("--crossover", 0, 1)) p.ga.crossover = *v;
    if (const auto v = args.number("--mutation", 0, 1)) p.ga.mutation = *v;
    if (const auto v = args.integer("--stall", 1, 100000)) p.ga.stall = static_cast<int>(*v);
    if (const auto v = args.integer("--generations", 1, 1000000)) p.ga.max_generations = static_cast<int>(*v);
    if (const auto v = args.number("--initial-density", 1e-6, 1)) p.ga.initial_density = *v;
    if (const auto s = args.integer("--seed", 0, 0xffffffffll)) p.ga.seed = static_cast<std::uint64_t>(*s);
    if (const auto t = args.number("--background-threshold", -1e30, 1e30)) p.background.threshold = *t;
    if (args.flag("--no-background-removal")) p.background.enabled = false;
    const auto out = args.value("-o");
    const io::ReadOptions ro = parse_volume_options(args, global);
    const auto files = args.positionals();
    args.finish();
    if (files.size() != 1) throw UsageError("rules learn takes exactly one FILE (see vistf rules --help)");
    if (!out) throw UsageError("rules learn needs -o RULES.json");
    if (!lo.labels) throw UsageError("rules learn needs --labels (a label volume or PNG masks of the slices)");
    validate(p);
    check_outputs({{"-o", out, {".json"}}}, inputs_of(files[0], lo));

    const Volume volume = io::read_volume(files[0], ro);
    warn(volume.warnings, report.json());  // what the reader repaired or chose (a 4-D file's frame, a slice gap)
    report.json()["frame"] = volume.frame;  // of a 4-D file; frames: how many it holds
    report.json()["frames"] = volume.frames;
    const auto labels = read_labels(lo, volume, ro);
    report.stage("read");
    gpu::Context ctx = make_context(global);
    const LearnResult r = learn_rules(ctx, volume, labels->slices, p, *global.progress);
    report.stages({{"features", r.timings_s.background + r.timings_s.attributes + r.timings_s.distributions},
                   {"ga", r.timings_s.ga},
                   {"refinement", r.timings_s.refinement}});

    const std::filesystem::path rules_path(*out);
    RuleTemplate tm = r.rules;
    tm.provenance["source"] = std::filesystem::absolute(files[0]).lexically_normal().string();
    tm.provenance["labels"] = *lo.labels;
    save_rule_template(rules_path, tm);
    std::vector<std::string> written{rules_path.string()};
    for (const auto& path : write_pictures_beside(rules_path, learn_pictures(volume, labels->slices, r))) written.push_back(path);
    for (const auto& w : written) tell(global, "wrote %s\n", w.c_str());
    tell(global, "%zu rules of %zu candidates, fitness %.4f after %d generations\n", tm.rules.size(), r.candidates, r.ga.best_fitness, r.ga.generations);
    const std::string kept = tm.refinement->sel2d ? "the " + std::to_string(tm.refinement->sel2d) + " heaviest 2-D components per slice" : "every 2-D component";
    tell(global, "learned refinement: threshold %d, %s; Dice %.4f on the labelled slices (the thesis's threshold: %d)\n", tm.refinement->threshold,
         kept.c_str(), tm.refinement->labelled_dice, tm.mean_target);

    const RuleSpace space = tm.space();
    auto& j = report.json();
    j["input"] = files[0];
    j["labels"] = *lo.labels;
    j["device"] = ctx.device_name();
    j["outputs"] = written;
    j["slices"] = labels->slices.slices;
    j["axis"] = std::string(1, "xyz"[labels->slices.axis]);
    std::vector<std::string> names, texts;
    for (const auto a : p.attributes.attributes) names.emplace_back(attribute_name(a));
    for (const Rule& rule : tm.rules) texts.push_back(rule_text(space, rule));
    j["attributes"] = names;
    j["background_rule"] = r.background.rule;
    j["nonbackground_voxels"] = r.background.foreground_voxels;
    j["target_samples"] = r.target_samples;
    j["other_samples"] = r.other_samples;
    j["candidates"] = r.candidates;
    j["selected_rules"] = texts;
    j["best_fitness"] = r.ga.best_fitness;
    j["fitness_curve"] = r.ga.fitness_curve;
    j["mean_fitness_curve"] = r.ga.mean_curve;
    j["generations"] = r.ga.generations;
    j["evaluations"] = r.ga.evaluations;
    j["mean_target"] = tm.mean_target;
    j["learning_dice"] = r.learning_dice;
    j["refinement"] = {{"threshold", tm.refinement->threshold}, {"sel2d", tm.refinement->sel2d}, {"labelled_dice", tm.refinement->labelled_dice}};
    j["target_share"] = tm.training->target_share;
    j["seed"] = p.ga.seed;
    j["timings_s"]["attributes"] = r.timings_s.attributes;
    j["timings_s"]["local_distributions"] = r.timings_s.distributions;
    report.write();
    return 0;
}

int rules_apply(std::vector<std::string> argv, const GlobalOptions& global) {
    ArgParser args("rules apply", std::move(argv));
    Report report("rules apply", args.value("--report"));
    const LabelOptions lo = label_options(args);
    const auto rules_file = args.value("--rules");
    RuleApplyParams p;
    if (const auto m = args.value("--refine")) p.refine.mode = parse_refine_mode(*m);
    if (const auto n = args.integer("--max-sel2d", 1, 1000)) p.refine.max_sel2d = static_cast<int>(*n);
    Enhancement enhancement;
    if (const auto k = args.number("--k", 0, 100)) enhancement.k = *k;
    if (const auto c = args.number("--context", 0, 1)) enhancement.context = *c;
    const auto tf_arg = args.value("--tf");
    const TfUnits tf_units = parse_tf_units(args.value("--tf-units").value_or("auto"));
    const auto out = args.value("-o");
    const auto render_out = args.value("--render");
    const auto size = size_option(args);
    CameraSpec camera = camera_options(args);
    const ViewFrameOptions frame_opts = frame_options(args);
    const io::ReadOptions ro = parse_volume_options(args, global);
    const auto files = args.positionals();
    args.finish();
    if (files.size() != 1) throw UsageError("rules apply takes exactly one FILE (see vistf rules --help)");
    if (!rules_file) throw UsageError("rules apply needs --rules RULES.json (made by `vistf rules learn`)");
    if (!out) throw UsageError("rules apply needs -o TARGET.nii.gz");
    validate(p, lo.labels.has_value());
    std::vector<std::string> inputs = inputs_of(files[0], lo);
    inputs.push_back(*rules_file);
    if (tf_arg) inputs.push_back(tf_argument_file(*tf_arg));
    check_outputs({{"-o", out, {".nii", ".nii.gz"}}, {"--render", render_out, {".png"}}}, inputs);
    const RuleTemplate tm = load_rule_template(*rules_file);
    const std::optional<TfChoice> tf_choice = tf_arg ? std::optional<TfChoice>(choose_tf(*tf_arg)) : std::nullopt;

    const Volume volume = io::read_volume(files[0], ro);
    warn(volume.warnings, report.json());  // what the reader repaired or chose (a 4-D file's frame, a slice gap)
    camera.frame = view_frame(volume.patient_axes, frame_opts);
    const TransferFunction tf = tf_choice ? tf_choice->for_volume(volume, tf_units) : intensity_gradient_tf();
    if (tf_choice) warn(tf_fit_warnings(*tf_choice, tf, volume, files[0], tf_units), report.json());
    report.json()["frame"] = volume.frame;  // of a 4-D file; frames: how many it holds
    report.json()["frames"] = volume.frames;
    const auto labels = read_labels(lo, volume, ro);
    report.stage("read");
    gpu::Context ctx = make_context(global);
    const ApplyResult r = apply_rules(ctx, volume, tm, labels ? &labels->slices : nullptr, labels && labels->truth ? &*labels->truth : nullptr, p,
                                      *global.progress);
    report.stages({{"attributes", r.timings_s.attributes},
                   {"evaluation", r.timings_s.evaluation},
                   {"refinement", r.timings_s.refinement},
                   {"baseline", r.timings_s.baseline}});
    warn(r.warnings, report.json());

    const std::filesystem::path out_path(*out);
    io::write_nifti(out_path, target_volume(volume, r));
    std::vector<std::string> written{out_path.string()};
    for (const auto& path : write_pictures_beside(out_path, apply_pictures(volume, r, labels ? &labels->slices : nullptr, tm))) written.push_back(path);
    report.stage("images");
    if (render_out) {
        RenderSettings s;
        s.width = size[0];
        s.height = size[1];
        write_png(*render_out, render_enhanced(ctx, volume, tf, r.refinement.refined, enhancement, s, camera).sheet);
        written.push_back(*render_out);
        report.stage("render");
    }
    for (const auto& w : written) tell(global, "wrote %s\n", w.c_str());

    auto& j = report.json();
    j["input"] = files[0];
    j["rules"] = *rules_file;
    j["device"] = ctx.device_name();
    j["outputs"] = written;
    j["refine"] = refine_mode_name(r.refine_mode);
    j["k"] = enhancement.k;
    j["context"] = enhancement.context;
    j["threshold"] = r.refinement.threshold;
    j["sel2d"] = r.refinement.sel2d;
    j["sel2d_trace"] = r.refinement.sel2d_trace;
    j["target_voxels"] = static_cast<std::size_t>(std::count_if(r.refinement.refined.begin(), r.refinement.refined.end(), [](std::uint8_t c) { return c > 0; }));
    j["nonbackground_voxels"] = r.background.foreground_voxels;
    if (r.fit) j["template_fit"] = template_fit_json(*r.fit);
    if (labels) {
        j["labels"] = *lo.labels;
        j["slices"] = labels->slices.slices;
        j["labelled_dice"] = r.refinement.labelled_dice;
    }
    if (r.agreement) {
        j["dice"] = r.agreement->dice;
        j["precision"] = r.agreement->precision;
        j["recall"] = r.agreement->recall;
        tell(global, "Dice %.4f (precision %.4f, recall %.4f) over all slices\n", r.agreement->dice, r.agreement->precision, r.agreement->recall);
    }
    if (r.baseline) {
        nlohmann::json b = {{"interval", {r.baseline->lo, r.baseline->hi}}, {"labelled_dice", r.baseline->labelled_dice}};
        if (r.baseline_agreement) {
            b.update(agreement_json(*r.baseline_agreement));
            tell(global, "interval baseline: Dice %.4f\n", r.baseline_agreement->dice);
        }
        j["baseline"] = b;
    }
    report.write();
    return 0;
}

}  // namespace

int cmd_rules(std::vector<std::string> argv, const GlobalOptions& global) {
    if (argv.empty()) throw UsageError("rules needs a command: learn or apply (see vistf rules --help)");
    if (argv[0] == "--help" || argv[0] == "-h") {
        std::fputs(kRulesHelp, stdout);
        std::fputs(kVolumeOptionsHelp, stdout);
        return 0;
    }
    const std::string sub = argv[0];
    argv.erase(argv.begin());
    if (std::find(argv.begin(), argv.end(), "--help") != argv.end()) {
        std::fputs(kRulesHelp, stdout);
        std::fputs(kVolumeOptionsHelp, stdout);
        return 0;
    }
    if (sub == "learn") return rules_learn(std::move(argv), global);
    if (sub == "apply") return rules_apply(std::move(argv), global);
    throw UsageError("unknown rules command \"" + sub + "\" (use learn or apply; see vistf rules --help)");
}

}  // namespace vistf::cli
