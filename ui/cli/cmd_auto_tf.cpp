// `vistf auto-tf FILE -o tf.json`: the visibility-driven 2-D TF (Wang, Chapter 3): opacity
// per IGM bin by Newton's method on the JS divergence between observed and target
// visibility, colours from the normalized cut of the IGM histogram in CIELAB.
#include <cstdio>
#include <filesystem>

#include "compute/autotf/color_tf.hpp"
#include "compute/autotf/optimize.hpp"
#include "compute/autotf/target.hpp"
#include "compute/histogram/igm_histogram.hpp"
#include "compute/visibility/visibility.hpp"
#include "engine/gpu/context.hpp"
#include "engine/io/volume_reader.hpp"
#include "engine/render/gpu_renderer.hpp"
#include "engine/render/image_io.hpp"
#include "engine/util/errors.hpp"
#include "ui/cli/arg_parser.hpp"
#include "ui/cli/commands.hpp"
#include "ui/cli/report.hpp"
#include "ui/cli/volume_options.hpp"

namespace vistf::cli {

namespace {

const char* const kHelp =
    "usage: vistf auto-tf FILE -o TF.json [options] [--render OUT.png] [--report FILE.json]\n"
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
    "  --views N           viewpoints (default 6: the axis views)\n"
    "  --iterations N      Newton iterations (default 10); --tolerance D stops earlier\n"
    "  --step S            Newton step (default 0.05)\n"
    "  --segments K        colour segments (default 10)\n"
    "  --render OUT.png    render the TF: OUT.png (default view) and OUT_views.png (six views)\n";

}  // namespace

int cmd_auto_tf(std::vector<std::string> argv, const GlobalOptions& global) {
    ArgParser args("auto-tf", std::move(argv));
    if (args.flag("--help")) {
        std::fputs(kHelp, stdout);
        std::fputs(kVolumeOptionsHelp, stdout);
        return 0;
    }
    Report report("auto-tf", args.value("--report"));
    const std::string target_name = args.value("--target").value_or("int");
    const bool baseline = target_name == "prop-int" || target_name == "prop-gmag";
    TargetParams tp;
    if (!baseline) {
        const auto t = parse_target_strategy(target_name);
        if (!t) throw UsageError("--target must be int, gmag, occ-int, occ-gmag, prop-int or prop-gmag, got \"" + target_name + "\"");
        tp.strategy = *t;
    }
    if (const auto x = args.number("--threshold", 0, 1)) tp.threshold = *x;
    if (const auto x = args.number("--prior-int", 0, 255)) tp.prior_intensity = *x;
    if (const auto x = args.number("--prior-sigma", 0.1, 1000)) tp.prior_sigma = *x;
    VisibilityParams vp;
    if (const auto x = args.integer("--views", 1, 1000)) vp.views = static_cast<int>(*x);
    NewtonParams np;
    if (const auto x = args.integer("--iterations", 0, 1000)) np.iterations = static_cast<int>(*x);
    if (const auto x = args.number("--tolerance", 0, 1)) np.tolerance = *x;
    if (const auto x = args.number("--step", 1e-6, 10)) np.step = *x;
    ColorTfParams cp;
    if (const auto x = args.integer("--segments", 1, 1000)) cp.segments = static_cast<int>(*x);
    const auto out = args.value("-o");
    const auto render_out = args.value("--render");
    const io::ReadOptions ro = parse_volume_options(args);
    const auto files = args.positionals();
    args.finish();
    if (files.size() != 1) throw UsageError("auto-tf takes exactly one FILE (see vistf auto-tf --help)");
    if (!out) throw UsageError("auto-tf needs -o TF.json");
    require_output_folder(*out, "-o");
    if (render_out) require_output_folder(*render_out, "--render");

    const Volume volume = io::read_volume(files[0], ro);
    report.stage("read");
    const VolumeRenderData vol = prepare_volume(volume);
    gpu::ContextOptions co;
    co.device_name = global.device;
    gpu::Context ctx(gpu::with_environment(co));
    report.stage("prepare");
    const IgmHistogram occ16 = igm_histogram_gpu(ctx, vol, 256, 16);
    const IgmHistogram occ256 = igm_histogram_gpu(ctx, vol, 256, 256);
    report.stage("histogram");

    const std::size_t bins = 256 * 16;
    std::vector<float> opacity(bins);
    for (std::size_t b = 0; b < bins; ++b) {
        // Initial TF (and the prop-* baselines): opacity proportional to the bin's intensity
        // or gradient magnitude, at most 0.5 per reference length.
        const double x = target_name == "prop-gmag" ? ((b / 256) + 0.5) / 16.0 : ((b % 256) + 0.5) / 256.0;
        opacity[b] = occ16.counts[b] > 0 ? static_cast<float>(0.5 * x) : 0.0f;
    }
    GpuVisibility gv(ctx, vol, vp);
    std::vector<double> js;
    std::vector<double> q;
    if (!baseline) {
        q = target_visibility(occ16.counts, 256, tp);
        std::fprintf(stderr, "auto-tf: %d Newton iterations over %d views\n", np.iterations, vp.views);
        const NewtonResult r = optimize_opacity([&](const std::vector<float>& a) { return gv.compute(a); }, opacity, q, vp.step, np);
        opacity = r.opacity;
        js = r.js_divergence;
        for (std::size_t k = 0; k < js.size(); ++k) std::fprintf(stderr, "auto-tf: iteration %zu: D_JS %.4f\n", k, js[k]);
    }
    report.stage("optimization");

    cp.ncut.seed = 0;
    const ColorTf colors = color_transfer_function(occ256.counts, 256, 256, {256, 16}, cp);
    report.json()["timings_s"]["ncut"] = colors.segmentation.timings_s.total;
    report.stage("color");

    TransferFunction tf;
    tf.intensity_bins = 256;
    tf.gradient_bins = 16;
    for (std::size_t b = 0; b < bins; ++b) tf.rgba.push_back({colors.bin_rgb[b][0], colors.bin_rgb[b][1], colors.bin_rgb[b][2], opacity[b]});
    tf.intensity_domain = std::array<double, 2>{vol.range.min, vol.range.max};
    tf.gradient_max = vol.gradient_max;
    tf.provenance = {{"method", "visibility-driven 2-D TF (JS divergence, Newton; Wang ch. 3)"},
                     {"input", files[0]},
                     {"parameters", {{"target", target_name}, {"threshold", tp.threshold}, {"views", vp.views}, {"iterations", np.iterations},
                                     {"step", np.step}, {"segments", cp.segments},
                                     {"prior_int", tp.prior_intensity ? nlohmann::json(*tp.prior_intensity) : nlohmann::json(nullptr)},
                                     {"prior_sigma", tp.prior_sigma}}},
                     {"js_divergence", js}};
    save_transfer_function(*out, tf);
    std::printf("wrote %s%s\n", out->c_str(), js.empty() ? "" : (" (D_JS " + std::to_string(js.front()) + " -> " + std::to_string(js.back()) + ")").c_str());

    if (render_out) {
        RenderSettings s;
        const TfRenderData tfd = prepare_tf(tf, vol, s.step);
        GpuRenderer renderer(ctx, vol);
        renderer.set_transfer_function(tfd);
        write_png(*render_out, renderer.render(make_render_params(make_camera(CameraSpec{}, vol.extent), s, vol, tfd)));
        std::vector<RenderParams> views;
        RenderSettings small = s;
        small.width = small.height = 256;
        const TfRenderData tfs = prepare_tf(tf, vol, small.step);
        renderer.set_transfer_function(tfs);
        for (const auto& v : axis_view_names()) {
            CameraSpec c;
            c.axis_view = v;
            views.push_back(make_render_params(make_camera(c, vol.extent), small, vol, tfs));
        }
        const std::filesystem::path rp(*render_out);
        const auto sheet = rp.parent_path() / (rp.stem().string() + "_views" + rp.extension().string());
        write_png(sheet, contact_sheet(renderer.render_batch(views), 3));
        std::printf("wrote %s and %s\n", render_out->c_str(), sheet.c_str());
        report.stage("render");
    }
    auto& j = report.json();
    j["input"] = files[0];
    j["target"] = target_name;
    j["js_divergence"] = js;
    j["segments"] = colors.segmentation.segment_sizes.size();
    j["segment_lab"] = colors.lab;
    j["segment_rgb"] = colors.rgb;
    j["ncut_value"] = colors.segmentation.ncut_value;
    j["views"] = vp.views;
    j["output"] = *out;
    report.write();
    return 0;
}

}  // namespace vistf::cli
