// `vistf auto-tf FILE -o tf.json`: the visibility-driven 2-D TF (Wang, Chapter 3): opacity
// per IGM bin by Newton's method on the JS divergence between observed and target
// visibility, colours from the normalized cut of the IGM histogram in CIELAB.
#include <cstdio>
#include <filesystem>

#include "compute/autotf/auto_tf.hpp"
#include "compute/autotf/diagnostics.hpp"
#include "engine/gpu/context.hpp"
#include "engine/io/volume_reader.hpp"
#include "engine/render/image_io.hpp"
#include "engine/render/pictures_beside.hpp"
#include "engine/util/errors.hpp"
#include "ui/cli/arg_parser.hpp"
#include "ui/cli/commands.hpp"
#include "ui/cli/report.hpp"
#include "ui/cli/view_options.hpp"
#include "ui/cli/volume_options.hpp"

namespace vistf::cli {

namespace {

const char* const kHelp =
    "usage: vistf auto-tf FILE -o TF.json [options] [--render OUT.png] [--report FILE.json]\n"
    "       vistf auto-tf --compare FILE -o SHEET.png [options]\n"
    "\n"
    "An automatic 2-D TF (256 intensity x 16 gradient-magnitude bins): opacities by Newton's\n"
    "method on the Jensen-Shannon divergence between the visibility seen from --views\n"
    "viewpoints and a target, colours by normalized cut of the 256 x 256 log IGM histogram\n"
    "mapped into CIELAB at L = 60.\n"
    "  --target T          int (default), gmag, occ-int, occ-gmag; or the baselines without\n"
    "                      optimisation prop-int, prop-gmag (opacity proportional to it)\n"
    "  --threshold X       bins with occurrence < X x voxels get zero target (default 1e-5)\n"
    "  --prior-int I       prior-knowledge intensity 0..255 (Gaussian weight on the target)\n"
    "  --prior-sigma S     its width in intensity bins (default 20)\n"
    "  --views all6|N      viewpoints: all6 (the default) or 6 are the axis views, another N\n"
    "                      spreads N on a sphere (as render --views takes it)\n"
    "  --rays N            rays per view side (default: the volume's largest dimension, at most 256)\n"
    "  --iterations N      Newton iterations (default 10); --tolerance D stops earlier\n"
    "  --newton-step S     Newton step s (default 0.05; --step is the old name of this option)\n"
    "  --step-rule R       limit (default): the full diagonal Newton step, each opacity moving by\n"
    "                      at most s per iteration; scale: s times the Newton step, the literal\n"
    "                      form of the thesis's eq. 3.13 (limit converges better on real data)\n"
    "  --opacity-scale auto|K  after Newton, every bin's optical depth times K (alpha ->\n"
    "                      1 - (1 - alpha)^K); auto (default): the largest K in sqrt(2), 2, ... 16\n"
    "                      at which D_JS is no worse than Newton's, so the TF is as opaque as its\n"
    "                      visibility allows; 1 keeps Newton's TF (the thesis's form). The TF\n"
    "                      written, its rendering and the reported D_JS are all of the scaled TF\n"
    "  --segments K        colour segments (default 10)\n"
    "  --render OUT.png    render the TF: OUT.png (default view) and OUT_views.png (six views)\n"
    "  --compare           instead, render the six variants of Fig. 3.4 side by side into -o (PNG):\n"
    "                      int, gmag, occ-int / occ-gmag, prop-int, prop-gmag (same colours)\n"
    "  --tile N            --compare's tile size in pixels (default 384)\n"
    "  --exposure auto|G   display gain of --render and --compare images (as vistf render): auto\n"
    "                      (default) meters the foreground to a mean luma of 115/255; the TF and\n"
    "                      its D_JS are unchanged, only the picture is brighter\n"
    "Beside TF.json it writes TF_histogram.png (the log IGM histogram, gradient upwards, with the\n"
    "colour segments' boundaries and centroids), TF_visibility.png (intensity marginals of the\n"
    "target in black, the visibility before in blue and after in red) and TF_convergence.png\n"
    "(D_JS per iteration).\n";

// Options to parameters; ranges are checked again by validate() below the CLI.
AutoTfParams parse_params(ArgParser& args, const GlobalOptions& global) {
    AutoTfParams p;
    p.target = args.value("--target").value_or("int");  // checked by validate()
    if (const auto x = args.number("--threshold", 0, 1)) p.target_params.threshold = *x;
    if (const auto x = args.number("--prior-int", 0, 255)) p.target_params.prior_intensity = *x;
    if (const auto x = args.number("--prior-sigma", 0.1, 1000)) p.target_params.prior_sigma = *x;
    p.visibility.backend = resolve_backend(global.backend);
    if (const auto x = args.value("--views")) p.visibility.views = parse_views(*x);
    if (const auto x = args.integer("--rays", 16, 2048)) p.visibility.image = static_cast<std::uint32_t>(*x);
    if (!global.quiet)  // each evaluation as it lands (the first also records the rays)
        p.newton.on_evaluation = [](int k, double js) { std::fprintf(stderr, "auto-tf: iteration %d: D_JS %.4f\n", k, js); };
    if (const auto x = args.integer("--iterations", 0, 1000)) p.newton.iterations = static_cast<int>(*x);
    if (const auto x = args.number("--tolerance", 0, 1)) p.newton.tolerance = *x;
    if (const auto x = args.number("--newton-step", 1e-6, 10)) p.newton.step = *x;
    else if (const auto y = args.number("--step", 1e-6, 10)) p.newton.step = *y;  // the old name
    if (const auto r = args.value("--step-rule")) p.newton.rule = parse_step_rule(*r);
    if (const auto k = auto_or_number(args, "--opacity-scale", 1, 64, false, "a factor in [1, 64]")) p.opacity_scale = *k;
    if (const auto x = args.integer("--segments", 1, 1000)) p.color.segments = static_cast<int>(*x);
    return p;
}

int compare(const std::string& input, const DeviceVolume& volume, const AutoTfParams& params, double exposure, std::uint32_t tile,
            const std::string& out, Report& report, const GlobalOptions& global, const ViewFrame& frame) {
    const AutoTfComparison c = run_auto_tf_comparison(volume, params, tile, *global.progress, exposure, frame);
    report.stages({{"histogram", c.timings_s.histogram},
                   {"color", c.timings_s.color},
                   {"visibility_setup", c.timings_s.visibility_setup},
                   {"optimization_and_render", c.timings_s.optimization_and_render}});
    write_png(out, c.sheet);
    tell(global, "wrote %s: int, gmag, occ-int / occ-gmag, prop-int, prop-gmag\n", out.c_str());
    nlohmann::json variants = nlohmann::json::array();
    for (const auto& v : c.variants)
        variants.push_back({{"target", v.target},
                            {"js_divergence", v.js_divergence},
                            {"opacity_scale", v.opacity_scale},
                            {"js_divergence_to_int_target", v.js_divergence_to_int_target}});
    auto& j = report.json();
    j["visibility_runs"] = c.visibility_runs;
    j["backend"] = backend_name(c.backend);
    j["input"] = input;
    j["compare"] = variants;
    j["layout"] = "3 columns: int, gmag, occ-int / occ-gmag, prop-int, prop-gmag";
    j["exposure_gain"] = c.exposure_gain;
    j["output"] = out;
    j["outputs"] = {out};  // every file written, as every command's report lists them
    report.write();
    return 0;
}

}  // namespace

int cmd_auto_tf(std::vector<std::string> argv, const GlobalOptions& global) {
    ArgParser args("auto-tf", std::move(argv));
    if (args.flag("--help")) {
        std::fputs(kHelp, stdout);
        std::fputs(kFrameOptionsHelp, stdout);
        std::fputs(kVolumeOptionsHelp, stdout);
        return 0;
    }
    Report report("auto-tf", args.value("--report"));
    const bool compare_variants = args.flag("--compare");
    AutoTfParams params = parse_params(args, global);
    validate(params);  // before any work
    const auto out = args.value("-o");
    const auto render_out = args.value("--render");
    const double exposure = exposure_option(args);
    const auto tile = args.integer("--tile", 16, 4096);
    const ViewFrameOptions frame_opts = frame_options(args);
    const io::ReadOptions ro = parse_volume_options(args, global);
    const auto files = args.positionals();
    args.finish();
    if (files.size() != 1) throw UsageError("auto-tf takes exactly one FILE (see vistf auto-tf --help)");
    if (!out) throw UsageError("auto-tf needs -o TF.json");
    if (compare_variants && render_out) throw UsageError("--compare writes its sheet to -o; --render does not apply");
    if (tile && !compare_variants) throw UsageError("--tile applies to --compare only");
    check_outputs({{"-o", out, {compare_variants ? ".png" : ".json"}}, {"--render", render_out, {".png"}}}, {files[0]});

    params.source = files[0];
    const Volume volume = io::read_volume(files[0], ro);
    warn(volume.warnings, report.json());  // what the reader repaired or chose (a 4-D file's frame, a slice gap)
    report.json()["frame"] = volume.frame;  // of a 4-D file; frames: how many it holds
    report.json()["frames"] = volume.frames;
    report.stage("read");
    const ViewFrame frame = view_frame(volume.patient_axes, frame_opts);
    report.json()["view_frame"] = frame.convention;
    const VolumeRenderData vol = prepare_volume(volume);
    gpu::ContextOptions co;
    co.device_name = global.device;
    gpu::Context ctx(gpu::with_environment(co));
    const DeviceVolume device_volume(ctx, vol);  // uploaded once per layout, shared by every kernel
    report.stage("prepare");
    if (compare_variants) return compare(files[0], device_volume, params, exposure, tile ? static_cast<std::uint32_t>(*tile) : 384u, *out, report, global, frame);

    if (!is_baseline_target(params.target) && !global.quiet)
        std::fprintf(stderr, "auto-tf: %d Newton iterations over %d views\n", params.newton.iterations, params.visibility.views);
    AutoTfResult r = run_auto_tf(device_volume, params, *global.progress);
    report.stages({{"histogram", r.timings_s.histogram},
                   {"visibility_setup", r.timings_s.visibility_setup},
                   {"optimization", r.timings_s.optimization},
                   {"ncut", r.timings_s.ncut},
                   {"color", r.timings_s.color}});
    const std::vector<double>& js = r.js_divergence();
    save_transfer_function(*out, r.tf);
    const std::string summary = js.empty() ? ""
                                           : " (D_JS " + std::to_string(js.front()) + " -> " + std::to_string(r.js_divergence_shown()) + ", opacity scale " +
                                                 std::to_string(r.level->scale) + ")";
    tell(global, "wrote %s%s\n", out->c_str(), summary.c_str());

    std::vector<std::string> images;
    for (const auto& path : write_pictures_beside(*out, auto_tf_pictures(r))) {
        images.push_back(path);
        tell(global, "wrote %s\n", path.c_str());
    }

    std::vector<std::string> rendered_files;
    if (render_out) {
        RenderSettings settings;
        settings.exposure = exposure;
        const TfRenderings rendered = render_default_and_axis_views(device_volume, r.tf, settings, 256, frame);
        report.json()["exposure_gain"] = rendered.exposure_gain;
        write_png(*render_out, rendered.view);
        const std::filesystem::path rp(*render_out);
        const auto sheet = rp.parent_path() / (rp.stem().string() + "_views" + rp.extension().string());
        write_png(sheet, rendered.sheet);
        rendered_files = {*render_out, sheet.string()};
        tell(global, "wrote %s and %s\n", render_out->c_str(), sheet.c_str());
        report.stage("render");
    }
    auto& j = report.json();
    j["visibility_runs"] = r.visibility_runs;
    j["visibility_replay"] = r.visibility_replay;
    j["backend"] = backend_name(r.backend);  // what ran the optimisation's kernels
    j["input"] = files[0];
    j["target"] = params.target;
    j["js_divergence"] = js;
    j["opacity_scale"] = r.level ? r.level->scale : 1.0;
    // Of the TF written and rendered; the baselines have none.
    j["js_divergence_shown"] = r.level ? nlohmann::json(r.level->js_divergence) : nlohmann::json(nullptr);
    j["segments"] = r.colors.segmentation.segment_sizes.size();
    j["segment_lab"] = r.colors.lab;
    j["segment_rgb"] = r.colors.rgb;
    j["ncut_value"] = r.colors.segmentation.ncut_value;
    j["views"] = params.visibility.views;
    j["rays_per_view"] = r.rays_per_view;
    j["volume_uploads"] = device_volume.uploads();
    j["output"] = *out;
    j["images"] = images;
    j["outputs"] = {*out};  // every file written, as every command's report lists them
    for (const auto& f : images) j["outputs"].push_back(f);
    for (const auto& f : rendered_files) j["outputs"].push_back(f);
    report.write();
    return 0;
}

}  // namespace vistf::cli
