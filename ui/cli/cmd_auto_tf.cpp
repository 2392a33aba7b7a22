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
#include "engine/render/plot.hpp"
#include "engine/util/errors.hpp"
#include "ui/cli/arg_parser.hpp"
#include "ui/cli/commands.hpp"
#include "ui/cli/report.hpp"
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
    "  --views N           viewpoints (default 6: the axis views)\n"
    "  --iterations N      Newton iterations (default 10); --tolerance D stops earlier\n"
    "  --step S            Newton step s (default 0.05)\n"
    "  --step-rule R       limit (default): the full diagonal Newton step, each opacity moving by\n"
    "                      at most s per iteration; scale: s times the Newton step\n"
    "  --segments K        colour segments (default 10)\n"
    "  --render OUT.png    render the TF: OUT.png (default view) and OUT_views.png (six views)\n"
    "  --compare           instead, render the six variants of Fig. 3.4 side by side into -o (PNG):\n"
    "                      int, gmag, occ-int / occ-gmag, prop-int, prop-gmag (same colours)\n"
    "Beside TF.json it writes TF_histogram.png (the log IGM histogram, gradient upwards, with the\n"
    "colour segments' boundaries and centroids), TF_visibility.png (intensity marginals of the\n"
    "target in black, the visibility before in blue and after in red) and TF_convergence.png\n"
    "(D_JS per iteration).\n";

std::filesystem::path beside(const std::string& out, const std::string& suffix) {
    const std::filesystem::path p(out);
    return p.parent_path() / (p.stem().string() + suffix);
}

// Intensity marginal of a 256 x G distribution.
std::vector<double> intensity_marginal(const std::vector<double>& p, std::size_t ni = 256) {
    std::vector<double> m(ni, 0.0);
    for (std::size_t b = 0; b < p.size(); ++b) m[b % ni] += p[b];
    return m;
}

// The images people look at: the log IGM histogram with segment boundaries and centroids,
// target vs observed visibility (intensity marginals) before and after, the D_JS curve.
std::vector<std::string> write_diagnostics(const std::string& out, const IgmHistogram& h, const ColorTf& colors, const std::vector<double>& q,
                                           const std::optional<NewtonResult>& newton) {
    std::vector<std::string> written;
    const int w = h.intensity_bins, ht = h.gradient_bins, scale = 2;
    double top = 0;
    for (double c : h.counts) top = std::max(top, std::log1p(c));
    RgbaImage img;
    img.width = static_cast<std::uint32_t>(w * scale);
    img.height = static_cast<std::uint32_t>(ht * scale);
    img.rgba.assign(4 * std::size_t{img.width} * img.height, 1.0f);
    const auto& labels = colors.segmentation.labels;
    for (int y = 0; y < ht; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * w + x;
            const float grey = top > 0 ? static_cast<float>(1.0 - std::log1p(h.counts[i]) / top) : 1.0f;
            std::array<float, 3> c{grey, grey, grey};
            const int l = labels[i];
            // A boundary between two segments (not the fringe against empty bins).
            auto other = [&](std::size_t j) { return labels[j] >= 0 && labels[j] != l; };
            const bool edge = l >= 0 && ((x + 1 < w && other(i + 1)) || (y + 1 < ht && other(i + static_cast<std::size_t>(w))));
            if (edge) for (int k = 0; k < 3; ++k) c[k] = static_cast<float>(colors.rgb[static_cast<std::size_t>(l)][k] * 0.8);
            // Gradient magnitude upwards: image row 0 is the top gradient bin.
            for (int dy = 0; dy < scale; ++dy)
                for (int dx = 0; dx < scale; ++dx) {
                    float* px = &img.rgba[4 * ((static_cast<std::size_t>(ht - 1 - y) * scale + dy) * img.width + static_cast<std::size_t>(x) * scale + dx)];
                    px[0] = c[0]; px[1] = c[1]; px[2] = c[2];
                }
        }
    for (const auto& cen : colors.centroids)  // a dark cross on each centroid
        for (int d = -4; d <= 4; ++d)
            for (const auto& [dx, dy] : {std::pair{d, 0}, std::pair{0, d}}) {
                const int x = static_cast<int>(cen[0] * scale) + dx, y = static_cast<int>((ht - cen[1]) * scale) + dy;
                if (x < 0 || y < 0 || x >= static_cast<int>(img.width) || y >= static_cast<int>(img.height)) continue;
                float* px = &img.rgba[4 * (static_cast<std::size_t>(y) * img.width + static_cast<std::size_t>(x))];
                px[0] = 0.8f; px[1] = 0.0f; px[2] = 0.0f;
            }
    const auto hist = beside(out, "_histogram.png");
    write_png(hist, img);
    written.push_back(hist.string());
    if (!newton) return written;
    // Target (black), observed before (blue) and after (red): intensity marginals.
    const auto vis = beside(out, "_visibility.png");
    write_png(vis, line_plot({{intensity_marginal(q), {0, 0, 0}},
                              {intensity_marginal(newton->initial_visibility.distribution()), {0.2f, 0.35f, 0.9f}},
                              {intensity_marginal(newton->final_visibility.distribution()), {0.85f, 0.15f, 0.1f}}},
                             512, 256));
    written.push_back(vis.string());
    const auto conv = beside(out, "_convergence.png");
    double jmax = 0;
    for (double v : newton->js_divergence) jmax = std::max(jmax, v);
    write_png(conv, line_plot({{newton->js_divergence, {0.85f, 0.15f, 0.1f}}}, 400, 200, 0.0, std::max(jmax, 1e-6)));
    written.push_back(conv.string());
    return written;
}

}  // namespace

bool is_baseline(const std::string& target) { return target == "prop-int" || target == "prop-gmag"; }

struct DesignedOpacity {
    std::vector<float> opacity;
    std::vector<double> q;                ///< empty for the baselines
    std::optional<NewtonResult> newton;   ///< empty for the baselines
};

DesignedOpacity design_opacity(const std::string& target, TargetParams tp, const NewtonParams& np, const IgmHistogram& occ16, GpuVisibility& gv,
                               double step_voxels) {
    DesignedOpacity d;
    if (is_baseline(target)) {
        d.opacity = proportional_opacity(occ16.counts, 256, target == "prop-gmag");
        return d;
    }
    tp.strategy = *parse_target_strategy(target);
    d.q = target_visibility(occ16.counts, 256, tp);
    d.newton = optimize_opacity([&](const std::vector<float>& a) { return gv.compute(a); }, proportional_opacity(occ16.counts, 256, false), d.q, step_voxels, np);
    d.opacity = d.newton->opacity;
    return d;
}

TransferFunction assemble_tf(const std::vector<float>& opacity, const ColorTf& colors, const VolumeRenderData& vol) {
    TransferFunction tf;
    tf.intensity_bins = 256;
    tf.gradient_bins = 16;
    for (std::size_t b = 0; b < opacity.size(); ++b) tf.rgba.push_back({colors.bin_rgb[b][0], colors.bin_rgb[b][1], colors.bin_rgb[b][2], opacity[b]});
    tf.intensity_domain = std::array<double, 2>{vol.range.min, vol.range.max};
    tf.gradient_max = vol.gradient_max;
    return tf;
}

// Fig. 3.4's six variants, left to right and top to bottom: the four targets optimised,
// then the two proportional baselines.
const char* const kCompareVariants[] = {"int", "gmag", "occ-int", "occ-gmag", "prop-int", "prop-gmag"};

int cmd_auto_tf(std::vector<std::string> argv, const GlobalOptions& global) {
    ArgParser args("auto-tf", std::move(argv));
    if (args.flag("--help")) {
        std::fputs(kHelp, stdout);
        std::fputs(kVolumeOptionsHelp, stdout);
        return 0;
    }
    Report report("auto-tf", args.value("--report"));
    const bool compare = args.flag("--compare");
    const std::string target_name = args.value("--target").value_or("int");
    const bool baseline = is_baseline(target_name);
    TargetParams tp;
    if (!baseline && !parse_target_strategy(target_name))
        throw UsageError("--target must be int, gmag, occ-int, occ-gmag, prop-int or prop-gmag, got \"" + target_name + "\"");
    if (const auto x = args.number("--threshold", 0, 1)) tp.threshold = *x;
    if (const auto x = args.number("--prior-int", 0, 255)) tp.prior_intensity = *x;
    if (const auto x = args.number("--prior-sigma", 0.1, 1000)) tp.prior_sigma = *x;
    VisibilityParams vp;
    if (const auto x = args.integer("--views", 1, 1000)) vp.views = static_cast<int>(*x);
    NewtonParams np;
    if (!global.quiet)  // progress: each evaluation as it lands (the first also records the rays)
        np.on_evaluation = [](int k, double js) { std::fprintf(stderr, "auto-tf: iteration %d: D_JS %.4f\n", k, js); };
    if (const auto x = args.integer("--iterations", 0, 1000)) np.iterations = static_cast<int>(*x);
    if (const auto x = args.number("--tolerance", 0, 1)) np.tolerance = *x;
    if (const auto x = args.number("--step", 1e-6, 10)) np.step = *x;
    if (const auto r = args.value("--step-rule")) {
        if (*r == "limit") np.rule = NewtonParams::StepRule::limit;
        else if (*r == "scale") np.rule = NewtonParams::StepRule::scale;
        else throw UsageError("--step-rule must be limit or scale, got \"" + *r + "\"");
    }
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
    if (compare && render_out) throw UsageError("--compare writes its sheet to -o; --render does not apply");
    for (const auto& o : {std::optional<std::string>(out), render_out}) {
        std::error_code ec;
        if (o && std::filesystem::exists(*o, ec) && std::filesystem::equivalent(*o, files[0], ec)) throw UsageError(*o + " would overwrite the input volume");
    }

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

    cp.ncut.seed = 0;
    auto visibility = [&] {  // the volume on the device: part of the optimisation's time
        const auto t0 = std::chrono::steady_clock::now();
        auto gv = std::make_unique<GpuVisibility>(ctx, vol, vp);
        report.json()["timings_s"]["visibility_setup"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return gv;
    };
    if (compare) {
        // Colours are the same for every variant: the normalized cut of the IGM histogram.
        const ColorTf colors = color_transfer_function(occ256.counts, 256, 256, {256, 16}, cp);
        report.stage("color");
        const auto gvp = visibility();
        GpuVisibility& gv = *gvp;
        RenderSettings s;
        s.width = s.height = 384;
        GpuRenderer renderer(ctx, vol);
        std::vector<RgbaImage> tiles;
        nlohmann::json variants = nlohmann::json::array();
        TargetParams int_target = tp;
        int_target.strategy = TargetStrategy::int_;
        const std::vector<double> q_int = target_visibility(occ16.counts, 256, int_target);
        for (const char* target : kCompareVariants) {
            if (!global.quiet) std::fprintf(stderr, "auto-tf --compare: %s\n", target);
            const DesignedOpacity d = design_opacity(target, tp, np, occ16, gv, vp.step);
            const TfRenderData tfd = prepare_tf(assemble_tf(d.opacity, colors, vol), vol, s.step);
            renderer.set_transfer_function(tfd);
            tiles.push_back(renderer.render(make_render_params(make_camera(CameraSpec{}, vol.extent), s, vol, tfd)));
            // Every variant's divergence from the int target, so that the baselines compare too
            // (the optimised ones already observed their final TF).
            const VisibilityBins seen = d.newton ? d.newton->final_visibility : gv.compute(corrected_opacity(d.opacity, vp.step));
            const double js_int = js_divergence(seen.distribution(), q_int);
            variants.push_back({{"target", target}, {"js_divergence", d.newton ? nlohmann::json(d.newton->js_divergence) : nlohmann::json::array()},
                                {"js_divergence_to_int_target", js_int}});
        }
        report.stage("optimization_and_render");
        report.json()["visibility_runs"] = gv.recorded_runs();
        write_png(*out, contact_sheet(tiles, 3));
        std::printf("wrote %s: int, gmag, occ-int / occ-gmag, prop-int, prop-gmag\n", out->c_str());
        auto& j = report.json();
        j["input"] = files[0];
        j["compare"] = variants;
        j["layout"] = "3 columns: int, gmag, occ-int / occ-gmag, prop-int, prop-gmag";
        j["output"] = *out;
        report.write();
        return 0;
    }
    std::vector<double> js, q;
    std::optional<NewtonResult> newton;
    std::vector<float> opacity;
    {
        const auto gvp = visibility();
        GpuVisibility& gv = *gvp;
        if (!baseline && !global.quiet) std::fprintf(stderr, "auto-tf: %d Newton iterations over %d views\n", np.iterations, vp.views);
        DesignedOpacity d = design_opacity(target_name, tp, np, occ16, gv, vp.step);
        opacity = std::move(d.opacity);
        q = std::move(d.q);
        newton = std::move(d.newton);
        if (newton) js = newton->js_divergence;
        report.json()["visibility_runs"] = gv.recorded_runs();  // recorded by the first evaluation
    }
    report.stage("optimization");

    const ColorTf colors = color_transfer_function(occ256.counts, 256, 256, {256, 16}, cp);
    report.json()["timings_s"]["ncut"] = colors.segmentation.timings_s.total;
    report.stage("color");

    TransferFunction tf = assemble_tf(opacity, colors, vol);
    tf.provenance = {{"method", "visibility-driven 2-D TF (JS divergence, Newton; Wang ch. 3)"},
                     {"input", files[0]},
                     {"parameters", {{"target", target_name}, {"threshold", tp.threshold}, {"views", vp.views}, {"iterations", np.iterations},
                                     {"step", np.step}, {"step_rule", np.rule == NewtonParams::StepRule::limit ? "limit" : "scale"}, {"segments", cp.segments},
                                     {"prior_int", tp.prior_intensity ? nlohmann::json(*tp.prior_intensity) : nlohmann::json(nullptr)},
                                     {"prior_sigma", tp.prior_sigma}}},
                     {"js_divergence", js}};
    save_transfer_function(*out, tf);
    std::printf("wrote %s%s\n", out->c_str(), js.empty() ? "" : (" (D_JS " + std::to_string(js.front()) + " -> " + std::to_string(js.back()) + ")").c_str());

    const std::vector<std::string> images = write_diagnostics(*out, occ256, colors, q, newton);
    for (const auto& im : images) std::printf("wrote %s\n", im.c_str());

    if (render_out) {
        RenderSettings s;
        const TfRenderData tfd = prepare_tf(tf, vol, s.step);
        GpuRenderer renderer(ctx, vol);
        renderer.set_transfer_function(tfd);
        write_png(*render_out, renderer.render(make_render_params(make_camera(CameraSpec{}, vol.extent), s, vol, tfd)));
        std::vector<RenderParams> views;
        RenderSettings small = s;
        small.width = small.height = 256;
        for (const auto& v : axis_view_names()) {  // same step, so the same TF table
            CameraSpec c;
            c.axis_view = v;
            views.push_back(make_render_params(make_camera(c, vol.extent), small, vol, tfd));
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
    j["images"] = images;
    report.write();
    return 0;
}

}  // namespace vistf::cli
