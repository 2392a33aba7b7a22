#include "compute/autotf/auto_tf.hpp"

#include <chrono>
#include <filesystem>
#include <cstdio>
#include <memory>

#include "compute/visibility/visibility.hpp"
#include "engine/render/camera.hpp"
#include "engine/render/exposure.hpp"
#include "engine/render/gpu_renderer.hpp"
#include "engine/render/image_io.hpp"
#include "engine/util/errors.hpp"

namespace vistf {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct DesignedOpacity {
    std::vector<float> opacity;
    std::vector<double> q;               ///< empty for the baselines
    std::optional<NewtonResult> newton;  ///< empty for the baselines
    std::optional<OpacityLevel> level;   ///< empty for the baselines
};

// Opacities for one target: proportional for the baselines, else Newton from the
// int-proportional start, then the opacity level. `stage` names the Newton iterations in
// progress reports, `level_stage` the level's (none when empty).
DesignedOpacity design_opacity(const std::string& target, const AutoTfParams& params, const IgmHistogram& occurrence, GpuVisibility& gv,
                               const Progress& progress, const std::string& stage, const std::string& level_stage = {}) {
    DesignedOpacity d;
    if (is_baseline_target(target)) {
        d.opacity = proportional_opacity(occurrence.counts, kAutoTfIntensityBins, target == "prop-gmag");
        return d;
    }
    TargetParams tp = params.target_params;
    tp.strategy = *parse_target_strategy(target);
    d.q = target_visibility(occurrence.counts, kAutoTfIntensityBins, tp);
    NewtonParams np = params.newton;
    const int evaluations = np.iterations + 1;
    np.on_evaluation = [&, user = params.newton.on_evaluation](int k, double js) {
        progress.report(stage, static_cast<double>(k + 1) / evaluations);
        if (user) user(k, js);
    };
    d.newton = optimize_opacity(
        [&](const std::vector<float>& corrected) {
            progress.throw_if_cancelled(stage);  // between evaluations: each is one GPU submission
            return gv.compute(corrected);
        },
        proportional_opacity(occurrence.counts, kAutoTfIntensityBins, false), d.q, params.visibility.step, np);
    if (!level_stage.empty()) progress.report(level_stage, 0);
    d.level = choose_opacity_level([&](const std::vector<float>& corrected) { return gv.compute(corrected); }, *d.newton, d.q, params.visibility.step,
                                   params.opacity_scale, [&] { progress.throw_if_cancelled(level_stage.empty() ? stage : level_stage); });
    if (!level_stage.empty()) progress.report(level_stage, 1);
    d.opacity = d.level->opacity;
    return d;
}

TransferFunction assemble_tf(const std::vector<float>& opacity, const ColorTf& colors, const VolumeRenderData& vol) {
    TransferFunction tf;
    tf.intensity_bins = kAutoTfIntensityBins;
    tf.gradient_bins = kAutoTfGradientBins;
    for (std::size_t b = 0; b < opacity.size(); ++b) tf.rgba.push_back({colors.bin_rgb[b][0], colors.bin_rgb[b][1], colors.bin_rgb[b][2], opacity[b]});
    return pin_domains(std::move(tf), vol);
}

nlohmann::json provenance(const AutoTfParams& p, const std::string& target, const std::vector<double>& js, const std::optional<OpacityLevel>& level) {
    return {{"method", "visibility-driven 2-D TF (JS divergence, Newton; Wang ch. 3)"},
            {"parameters",
             {{"target", target},
              {"threshold", p.target_params.threshold},
              {"views", p.visibility.views},
              {"iterations", p.newton.iterations},
              {"step", p.newton.step},
              {"step_rule", step_rule_name(p.newton.rule)},
              {"segments", p.color.segments},
              {"prior_int", p.target_params.prior_intensity ? nlohmann::json(*p.target_params.prior_intensity) : nlohmann::json(nullptr)},
              {"prior_sigma", p.target_params.prior_sigma},
              {"opacity_scale", p.opacity_scale == kAutoOpacityScale ? nlohmann::json("auto") : nlohmann::json(p.opacity_scale)}}},
            {"js_divergence", js},
            {"opacity_scale", level ? level->scale : 1.0},
            {"js_divergence_shown", level ? nlohmann::json(level->js_divergence) : nlohmann::json(nullptr)}};
}

// The provenance run_auto_tf writes, with the volume's file when there is one.
nlohmann::json provenance_of(const AutoTfParams& p, const std::string& target, const std::vector<double>& js, const std::optional<OpacityLevel>& level) {
    nlohmann::json j = provenance(p, target, js, level);
    if (!p.source.empty()) j["input"] = std::filesystem::absolute(p.source).lexically_normal().string();
    return j;
}

}  // namespace

std::optional<AutoTfTargetOf> auto_tf_target_of(const nlohmann::json& provenance) {
    if (!provenance.is_object() || !provenance.contains("parameters") || !provenance["parameters"].is_object()) return std::nullopt;
    const auto& p = provenance["parameters"];
    if (!p.contains("target") || !p["target"].is_string()) return std::nullopt;
    const auto strategy = parse_target_strategy(p["target"].get<std::string>());
    if (!strategy) return std::nullopt;
    AutoTfTargetOf t;
    t.target = p["target"].get<std::string>();
    t.params.strategy = *strategy;
    auto number = [&](const char* key) { return p.contains(key) && p[key].is_number() ? std::optional<double>(p[key].get<double>()) : std::nullopt; };
    if (const auto v = number("threshold")) t.params.threshold = *v;
    t.params.prior_intensity = number("prior_int");
    if (const auto v = number("prior_sigma")) t.params.prior_sigma = *v;
    if (const auto v = number("views"); v && *v >= 1 && *v <= 1000) t.views = static_cast<int>(*v);
    return t;
}

namespace {

ColorTf colour_segments(const AutoTfParams& params, const AutoTfHistograms& h, const Progress& progress) {
    progress.throw_if_cancelled("colour");
    progress.report("colour", 0);
    ColorTfParams cp = params.color;
    ColorTf colors = color_transfer_function(h.colour.counts, static_cast<int>(kAutoTfIntensityBins), static_cast<int>(kColorHistogramGradientBins),
                                             {static_cast<int>(kAutoTfIntensityBins), static_cast<int>(kAutoTfGradientBins)}, cp);
    progress.report("colour", 1);
    return colors;
}

std::unique_ptr<GpuVisibility> make_visibility(const DeviceVolume& volume, const AutoTfParams& params, const Progress& progress, double& seconds) {
    progress.throw_if_cancelled("visibility");
    progress.report("visibility", 0);
    const auto t0 = Clock::now();
    auto gv = std::make_unique<GpuVisibility>(volume, params.visibility);
    seconds = since(t0);
    progress.report("visibility", 1);
    return gv;
}

}  // namespace

bool is_baseline_target(const std::string& target) { return target == "prop-int" || target == "prop-gmag"; }

void validate(const AutoTfParams& p) {
    if (!is_baseline_target(p.target) && !parse_target_strategy(p.target))
        throw InvalidParameter("target", "\"" + p.target + "\"", "int, gmag, occ-int, occ-gmag, prop-int, prop-gmag");
    const auto& t = p.target_params;
    if (!(t.threshold >= 0 && t.threshold <= 1)) throw InvalidParameter("threshold", t.threshold, "[0, 1]");
    if (t.prior_intensity && !(*t.prior_intensity >= 0 && *t.prior_intensity <= 255)) throw InvalidParameter("prior-int", *t.prior_intensity, "[0, 255]");
    if (!(t.prior_sigma > 0 && t.prior_sigma <= 1000)) throw InvalidParameter("prior-sigma", t.prior_sigma, "(0, 1000]");
    if (p.newton.iterations < 0 || p.newton.iterations > 1000) throw InvalidParameter("iterations", p.newton.iterations, "0..1000");
    if (!(p.newton.step > 0 && p.newton.step <= 10)) throw InvalidParameter("newton-step", p.newton.step, "(0, 10]");
    if (!(p.newton.tolerance >= 0 && p.newton.tolerance <= 1)) throw InvalidParameter("tolerance", p.newton.tolerance, "[0, 1]");
    if (!(p.opacity_scale == kAutoOpacityScale || (p.opacity_scale >= 1 && p.opacity_scale <= 64)))
        throw InvalidParameter("opacity-scale", p.opacity_scale, "auto or [1, 64]");
    if (p.color.segments < 1 || p.color.segments > 1000) throw InvalidParameter("segments", p.color.segments, "1..1000");
    validate(p.visibility);
}

const std::vector<double>& AutoTfResult::js_divergence() const {
    static const std::vector<double> none;
    return newton ? newton->js_divergence : none;
}

AutoTfHistograms auto_tf_histograms(const DeviceVolume& volume) {
    return {igm_histogram_gpu(volume, kAutoTfIntensityBins, kAutoTfGradientBins), igm_histogram_gpu(volume, kAutoTfIntensityBins, kColorHistogramGradientBins)};
}

AutoTfResult run_auto_tf(const DeviceVolume& volume, const AutoTfParams& params, const Progress& progress) {
    validate(params);
    const VolumeRenderData& vol = volume.data();
    AutoTfResult r;
    auto t = Clock::now();
    progress.report("histogram", 0);
    r.histograms = auto_tf_histograms(volume);
    progress.report("histogram", 1);
    r.timings_s.histogram = since(t);

    t = Clock::now();
    {
        const auto gv = make_visibility(volume, params, progress, r.timings_s.visibility_setup);
        DesignedOpacity d = design_opacity(params.target, params, r.histograms.occurrence, *gv, progress, "newton", "opacity level");
        r.opacity = std::move(d.opacity);
        r.q = std::move(d.q);
        r.newton = std::move(d.newton);
        r.level = std::move(d.level);
        r.visibility_runs = gv->recorded_runs();  // recorded by the first evaluation
        r.visibility_replay = gv->replays_on_host() ? "host" : gv->replays_on_cuda() ? "cuda" : gv->recorded_runs() > 0 ? "device" : "march";
        r.backend = gv->replays_on_cuda() ? Backend::cuda : Backend::vulkan;
        r.rays_per_view = gv->views().front().image[0];
    }
    r.timings_s.optimization = since(t);

    t = Clock::now();
    r.colors = colour_segments(params, r.histograms, progress);
    r.timings_s.ncut = r.colors.segmentation.timings_s.total;
    r.timings_s.color = since(t);

    r.tf = assemble_tf(r.opacity, r.colors, vol);
    r.tf.provenance = provenance_of(params, params.target, r.js_divergence(), r.level);
    return r;
}

AutoTfComparison run_auto_tf_comparison(const DeviceVolume& volume, const AutoTfParams& params, std::uint32_t tile_size, const Progress& progress,
                                        double exposure, const ViewFrame& frame) {
    const VolumeRenderData& vol = volume.data();
    AutoTfParams checked = params;
    checked.target = "int";
    validate(checked);
    if (tile_size < 16 || tile_size > 4096) throw InvalidParameter("tile-size", tile_size, "16..4096");
    if (!(exposure >= 0 && exposure <= 64)) throw InvalidParameter("exposure", exposure, "auto or (0, 64]");
    AutoTfComparison c;
    auto t = Clock::now();
    progress.report("histogram", 0);
    const AutoTfHistograms h = auto_tf_histograms(volume);
    progress.report("histogram", 1);
    c.timings_s.histogram = since(t);

    t = Clock::now();
    c.colors = colour_segments(params, h, progress);  // the same for every variant
    c.timings_s.color = since(t);

    t = Clock::now();
    const auto gv = make_visibility(volume, params, progress, c.timings_s.visibility_setup);
    RenderSettings shown;
    shown.width = shown.height = tile_size;
    const RenderSettings s = for_exposure(shown);
    GpuRenderer renderer(volume);
    TargetParams int_target = params.target_params;
    int_target.strategy = TargetStrategy::int_;
    const std::vector<double> q_int = target_visibility(h.occurrence.counts, kAutoTfIntensityBins, int_target);
    std::vector<RgbaImage> tiles;
    for (const char* target : kAutoTfComparisonTargets) {
        const std::string stage = std::string("variant ") + target;
        progress.report(stage, 0);
        const DesignedOpacity d = design_opacity(target, params, h.occurrence, *gv, progress, stage);
        AutoTfVariant v;
        v.target = target;
        if (d.newton) v.js_divergence = d.newton->js_divergence;
        if (d.level) v.opacity_scale = d.level->scale;
        v.tf = assemble_tf(d.opacity, c.colors, vol);
        v.tf.provenance = provenance_of(params, target, v.js_divergence, d.level);
        const TfRenderData tfd = prepare_tf(v.tf, vol, s.step);
        renderer.set_transfer_function(tfd);
        CameraSpec cam;
        cam.frame = frame;
        v.image = renderer.render(make_render_params(make_camera(cam, vol.extent), s, vol, tfd));
        // The optimised variants already observed the TF they show; the baselines are observed here.
        const VisibilityBins seen = d.level ? d.level->visibility : gv->compute(corrected_opacity(d.opacity, params.visibility.step));
        v.js_divergence_to_int_target = js_divergence(seen.distribution(), q_int);
        tiles.push_back(v.image);
        c.variants.push_back(std::move(v));
        progress.report(stage, 1);
    }
    c.visibility_runs = gv->recorded_runs();
    c.backend = gv->replays_on_cuda() ? Backend::cuda : Backend::vulkan;
    // One gain for every variant, so that their brightness compares.
    c.exposure_gain = expose(tiles, exposure, shown.background).gain;
    for (std::size_t i = 0; i < tiles.size(); ++i) c.variants[i].image = tiles[i];
    std::vector<std::string> labels;  // each tile: its target and D_JS of what it shows
    for (const auto& v : c.variants) {
        char js[32];
        std::snprintf(js, sizeof js, "  D_JS %.4f", v.js_divergence_to_int_target);
        labels.push_back(v.target + js);
    }
    c.sheet = labelled_sheet(tiles, 3, labels);
    c.timings_s.optimization_and_render = since(t);
    return c;
}

TfRenderings render_default_and_axis_views(const DeviceVolume& volume, const TransferFunction& tf, const RenderSettings& settings,
                                           std::uint32_t sheet_tile, const ViewFrame& frame) {
    const VolumeRenderData& vol = volume.data();
    const TfRenderData tfd = prepare_tf(tf, vol, settings.step);
    GpuRenderer renderer(volume);
    renderer.set_transfer_function(tfd);
    const RenderSettings s = for_exposure(settings);
    CameraSpec main;
    main.frame = frame;
    std::vector<RgbaImage> view{renderer.render(make_render_params(make_camera(main, vol.extent), s, vol, tfd))};
    RenderSettings small = s;
    small.width = small.height = sheet_tile;
    std::vector<RenderParams> params;
    for (const auto& name : axis_view_names()) {
        CameraSpec c;
        c.frame = frame;
        c.axis_view = name;
        params.push_back(make_render_params(make_camera(c, vol.extent), small, vol, tfd));
    }
    std::vector<RgbaImage> views = renderer.render_batch(params);
    // The default view meters the exposure; the six views take the same gain.
    TfRenderings r;
    r.exposure_gain = expose(view, settings.exposure, settings.background).gain;
    expose(views, r.exposure_gain, settings.background);
    r.view = std::move(view[0]);
    r.sheet = labelled_sheet(views, 3, axis_view_names());
    return r;
}

}  // namespace vistf
