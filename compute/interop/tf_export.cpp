#include "compute/interop/tf_export.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "compute/autotf/optimize.hpp"
#include "compute/autotf/target.hpp"
#include "compute/histogram/igm_histogram.hpp"
#include "compute/interop/separable_fit.hpp"
#include "compute/visibility/visibility_bins.hpp"
#include "engine/tf/interop/foreign_tf.hpp"
#include "engine/tf/interop/niivue_colormap.hpp"
#include "engine/tf/interop/paraview_preset.hpp"
#include "engine/tf/interop/slicer_files.hpp"
#include "engine/tf/interop/vtk_table.hpp"
#include "engine/util/atomic_file.hpp"
#include "engine/util/errors.hpp"

namespace vistf {

const char* name_of(TfExportFormat f) {
    switch (f) {
        case TfExportFormat::slicer_vp: return "slicer-vp";
        case TfExportFormat::slicer_json: return "slicer-json";
        case TfExportFormat::paraview: return "paraview";
        case TfExportFormat::vtk: return "vtk";
        case TfExportFormat::niivue: return "niivue";
    }
    return "?";
}

const char* file_extension_of(TfExportFormat f) {
    switch (f) {
        case TfExportFormat::slicer_vp: return ".vp";
        case TfExportFormat::slicer_json: return ".vp.json";
        case TfExportFormat::vtk: return ".vti";
        case TfExportFormat::paraview:
        case TfExportFormat::niivue: return ".json";
    }
    return "";
}

const char* form_of(TfExportFormat f) {
    switch (f) {
        case TfExportFormat::slicer_vp:
        case TfExportFormat::slicer_json: return "separable: scalar opacity(x) x gradient opacity(|grad|)";
        case TfExportFormat::paraview: return "1-D: opacity(x)";
        case TfExportFormat::vtk: return "2-D table";
        case TfExportFormat::niivue: return "1-D colormap x (|grad| / max)^gamma";
    }
    return "?";
}

std::optional<TfExportFormat> parse_tf_export_format(const std::string& name) {
    for (auto f : kTfExportFormats)
        if (name == name_of(f)) return f;
    return std::nullopt;
}

void validate(const TfExportParams& p) {
    validate(p.visibility);
    if (p.vtk_width < 2 || p.vtk_width > 4096 || p.vtk_height < 2 || p.vtk_height > 4096)
        throw InvalidParameter("vtk-size", std::to_string(p.vtk_width) + "x" + std::to_string(p.vtk_height), "2..4096 per axis");
    if (p.name.empty()) throw InvalidParameter("name", "\"\"", "a non-empty name");
    if (p.file_name.empty() || p.file_name.find('/') != std::string::npos) throw InvalidParameter("the file name", "\"" + p.file_name + "\"", "a name without a folder");
}

namespace {

// A TF's bins in absolute units: intensity over its domain, gradient over [0, its maximum].
struct Grid {
    double x0 = 0, x1 = 1, gmax = 1;
    std::uint32_t ni = 1, ng = 1;
    double x(std::uint32_t i) const { return x0 + (i + 0.5) * (x1 - x0) / ni; }
    double gm(std::uint32_t g) const { return (g + 0.5) * gmax / ng; }
    std::uint32_t bin_x(double v) const {
        const double t = (v - x0) / (x1 - x0) * ni;
        return static_cast<std::uint32_t>(std::clamp(t, 0.0, double(ni - 1)));
    }
    std::uint32_t bin_g(double v) const { return static_cast<std::uint32_t>(std::clamp(v / gmax * ng, 0.0, double(ng - 1))); }
};

// Opacity per reference length (the smallest spacing) at intensity x and gradient magnitude
// gm, as a tool shows a form.
using Shown = std::function<double(double x, double gm)>;

struct Forms {
    std::vector<ExportedFile> files;
    Shown shown;
    std::optional<double> gamma;
    bool exact = false;
};

// Gradient positions go out per mean voxel spacing, VTK's unit (separable_tf.hpp).
std::vector<FunctionPoint> points_at(const Grid& grid, const std::vector<double>& values, double gradient_scale) {
    std::vector<FunctionPoint> pts;
    for (std::uint32_t k = 0; k < values.size(); ++k) pts.push_back({gradient_scale > 0 ? grid.gm(k) * gradient_scale : grid.x(k), values[k]});
    return pts;
}

SeparableTf separable_of(const Grid& grid, const std::vector<double>& scalar, const std::vector<double>& gradient,
                         const std::vector<std::array<double, 3>>& colour, double unit, double mean_spacing, const std::string& name) {
    SeparableTf s;
    s.name = name;
    s.scalar_opacity = points_at(grid, scalar, 0);
    if (grid.ng > 1) s.gradient_opacity = points_at(grid, gradient, mean_spacing);
    for (std::uint32_t i = 0; i < grid.ni; ++i) s.color.push_back({grid.x(i), colour[i]});
    s.opacity_unit_mm = unit;
    return s;
}

Shown shown_separable(const SeparableTf& s, double reference, double mean_spacing) {
    return [s, reference, mean_spacing](double x, double gm) {
        const double t = s.gradient_opacity.empty() ? 1.0 : evaluate(s.gradient_opacity, gm * mean_spacing);
        const double a = std::clamp(evaluate(s.scalar_opacity, x) * t, 0.0, 1.0);
        return opacity_for_length(a, s.opacity_unit_mm.value_or(reference), reference);
    };
}

std::vector<ExportedFile> slicer_files(TfExportFormat f, const SeparableTf& s) {
    return {{"", f == TfExportFormat::slicer_vp ? write_slicer_vp(s) : write_slicer_vp_json(s)}};
}

}  // namespace

TfExportResult export_tf(const DeviceVolume& volume, const TransferFunction& tf_in, const TfExportParams& params, const Progress& progress) {
    validate(params);
    const VolumeRenderData& vol = volume.data();
    if (tf_in.rgba.size() != tf_in.bin_count()) throw InvalidParameter("the transfer function", std::to_string(tf_in.rgba.size()) + " entries", std::to_string(tf_in.bin_count()));
    const TransferFunction tf = pin_domains(gradient_in_mm(tf_in, vol.spacing), vol);
    const double reference = vol.min_spacing();
    const double mean_spacing = (vol.spacing[0] + vol.spacing[1] + vol.spacing[2]) / 3;
    const double unit = tf.opacity_unit_mm.value_or(reference);
    const Grid grid{tf.intensity_domain->at(0), tf.intensity_domain->at(1), tf.gradient_max.value_or(vol.gradient_max), tf.intensity_bins, tf.gradient_bins};

    // Occupancy of the TF's bins, from a fine histogram of the volume.
    progress.throw_if_cancelled("histogram");
    progress.report("histogram", 0);
    const int fine_i = 1024, fine_g = 256;
    const IgmHistogram fine = igm_histogram_gpu(volume, fine_i, fine_g);
    OpacityTable table{tf.intensity_bins, tf.gradient_bins, {}, std::vector<double>(tf.bin_count(), 0.0)};
    for (const auto& c : tf.rgba) table.alpha.push_back(c[3]);
    const double span = vol.range.max - vol.range.min;
    for (int g = 0; g < fine_g; ++g)
        for (int i = 0; i < fine_i; ++i) {
            const double n = fine.counts[i + std::size_t(fine_i) * g];
            if (n <= 0) continue;
            const double x = vol.range.min + (i + 0.5) / fine_i * span, gm = (g + 0.5) / fine_g * vol.gradient_max;
            table.weights[grid.bin_x(x) + std::size_t{grid.ni} * grid.bin_g(gm)] += n;
        }
    progress.report("histogram", 1);

    progress.throw_if_cancelled("fit");
    progress.report("fit", 0);
    const auto colour = opacity_weighted_colour(tf.rgba, tf.intensity_bins, tf.gradient_bins);
    const auto imported = imported_functions(tf_in, vol.spacing);  // before pinning, which changes the domains
    const std::string imported_format = imported ? tf.provenance["imported"]["format"].get<std::string>() : "";
    auto forms_of = [&](TfExportFormat f) {
        Forms out;
        switch (f) {
            case TfExportFormat::slicer_vp:
            case TfExportFormat::slicer_json: {
                SeparableTf s;
                if (imported && imported_format.rfind("slicer", 0) == 0) {
                    s = *imported;
                    out.exact = true;
                } else {
                    const auto fit = fit_separable(table);
                    s = separable_of(grid, fit.scalar, fit.gradient, colour, unit, mean_spacing, params.name);
                }
                s.name = params.name;
                out.files = slicer_files(f, s);
                out.shown = shown_separable(s, reference, mean_spacing);
                break;
            }
            case TfExportFormat::paraview: {
                SeparableTf s;
                if (imported && imported_format == "paraview") {
                    s = *imported;
                    out.exact = true;
                } else {
                    s = with_opacity_unit(separable_of(grid, fit_one_d(table), {}, colour, unit, mean_spacing, params.name), 1.0);
                    s.gradient_opacity.clear();
                }
                s.name = params.name;
                out.files = {{"", write_paraview_preset(s)}};
                out.shown = shown_separable(s, reference, mean_spacing);
                break;
            }
            case TfExportFormat::vtk: {
                VtkTable2D t;
                t.width = params.vtk_width;
                t.height = params.vtk_height;
                t.data_min = vol.range.min;
                t.data_max = vol.range.max;
                t.sample_distance_mm = params.visibility.step * reference;  // vistf's own step
                t.rgba.resize(std::size_t{t.width} * t.height * 4);
                for (std::uint32_t v = 0; v < t.height; ++v)
                    for (std::uint32_t u = 0; u < t.width; ++u) {
                        const double x = t.data_min + (u + 0.5) / t.width * (t.data_max - t.data_min);
                        const double gm = (v + 0.5) / t.height * t.gradient_top() / mean_spacing;  // per mm
                        const auto& c = tf.rgba[grid.bin_x(x) + std::size_t{grid.ni} * grid.bin_g(gm)];
                        float* texel = &t.rgba[4 * (u + std::size_t{t.width} * v)];
                        std::copy(c.begin(), c.begin() + 3, texel);
                        texel[3] = static_cast<float>(opacity_for_length(c[3], unit, t.sample_distance_mm));
                    }
                out.files = {{"", write_vtk_table_vti(t)}, {"_apply.py", vtk_apply_script(params.file_name, t)}};
                out.shown = [t, reference, mean_spacing](double x, double gm) {
                    const double span_t = t.data_max - t.data_min;
                    const auto u = static_cast<std::size_t>(std::clamp(span_t > 0 ? (x - t.data_min) / span_t * t.width : 0.0, 0.0, t.width - 1.0));
                    const auto v = static_cast<std::size_t>(std::clamp(gm * mean_spacing / t.gradient_top() * t.height, 0.0, t.height - 1.0));
                    return opacity_for_length(t.rgba[4 * (u + t.width * v) + 3], t.sample_distance_mm, reference);
                };
                break;
            }
            case TfExportFormat::niivue: {
                const auto fit = fit_gradient_power(table);
                NiivueColormap c;
                c.min = grid.x0;
                c.max = grid.x1;
                auto byte = [](double v) { return static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255)); };
                for (int k = 0; k < 256; ++k) {
                    const double x = grid.x0 + k * (grid.x1 - grid.x0) / 255.0;
                    const std::uint32_t i = grid.bin_x(x);
                    c.index.push_back(k);
                    c.r.push_back(byte(colour[i][0]));
                    c.g.push_back(byte(colour[i][1]));
                    c.b.push_back(byte(colour[i][2]));
                    // niivue's opacities carry no length: they are written per vistf's reference length.
                    c.a.push_back(byte(opacity_for_length(fit.scalar[i], unit, reference)));
                }
                out.files = {{"", write_niivue_colormap(c)}};
                out.gamma = fit.exponent;
                out.shown = [c, grid, gamma = fit.exponent](double x, double gm) {
                    const int k = static_cast<int>(std::lround(std::clamp((x - grid.x0) / (grid.x1 - grid.x0), 0.0, 1.0) * 255));
                    return std::clamp(c.a[k] / 255.0 * power_factor(gamma, gm / grid.gmax), 0.0, 1.0);
                };
                break;
            }
        }
        return out;
    };
    std::vector<Forms> forms;
    for (auto f : kTfExportFormats) forms.push_back(forms_of(f));
    progress.report("fit", 1);

    // The loss: opacity over the occupied bins, and the visibility of each form.
    progress.throw_if_cancelled("visibility");
    progress.report("visibility", 0);
    const Shown original = [&](double x, double gm) {
        return opacity_for_length(tf.rgba[grid.bin_x(x) + std::size_t{grid.ni} * grid.bin_g(gm)][3], unit, reference);
    };
    TfExportResult r;
    r.format = params.format;
    for (double w : table.weights) r.occupied_bins += w > 0;
    double voxels = 0, clamped = 0;
    const double vtk_top_mm = 0.25 * span / mean_spacing;
    for (int g = 0; g < fine_g; ++g)
        for (int i = 0; i < fine_i; ++i) {
            const double n = fine.counts[i + std::size_t(fine_i) * g];
            voxels += n;
            if ((g + 0.5) / fine_g * vol.gradient_max > vtk_top_mm) clamped += n;
        }
    r.vtk_gradient_clamped = voxels > 0 ? clamped / voxels : 0;
    const VisibilityParams& vp = params.visibility;
    auto visibility_table = [&](const Shown& shown) {
        std::vector<float> a(std::size_t{vp.intensity_bins} * vp.gradient_bins);
        for (std::uint32_t g = 0; g < vp.gradient_bins; ++g)
            for (std::uint32_t i = 0; i < vp.intensity_bins; ++i)
                a[i + std::size_t{vp.intensity_bins} * g] = static_cast<float>(
                    shown(vol.range.min + (i + 0.5) / vp.intensity_bins * span, (g + 0.5) / vp.gradient_bins * vol.gradient_max));
        return a;
    };
    GpuVisibility gv(volume, vp);
    const auto original_vis = gv.compute(corrected_opacity(visibility_table(original), vp.step)).distribution();
    std::vector<double> q = original_vis;
    r.target = "the visibility of the TF itself";
    const auto& prov = tf.provenance;
    if (prov.is_object() && prov.contains("parameters") && prov["parameters"].is_object() && prov["parameters"].contains("target") &&
        prov["parameters"]["target"].is_string()) {
        const auto& p = prov["parameters"];
        if (const auto strategy = parse_target_strategy(p["target"].get<std::string>())) {
            TargetParams tp;
            tp.strategy = *strategy;
            if (p.contains("threshold") && p["threshold"].is_number()) tp.threshold = p["threshold"].get<double>();
            if (p.contains("prior_int") && p["prior_int"].is_number()) tp.prior_intensity = p["prior_int"].get<double>();
            if (p.contains("prior_sigma") && p["prior_sigma"].is_number()) tp.prior_sigma = p["prior_sigma"].get<double>();
            const IgmHistogram occurrence = igm_histogram_gpu(volume, static_cast<int>(vp.intensity_bins), static_cast<int>(vp.gradient_bins));
            auto target = target_visibility(occurrence.counts, vp.intensity_bins, tp);
            if (std::any_of(target.begin(), target.end(), [](double v) { return v > 0; })) {
                q = std::move(target);
                r.target = "the auto-TF's target visibility (" + p["target"].get<std::string>() + ")";
            }
        }
    }
    r.js_divergence_original = js_divergence(original_vis, q);
    double norm = 0;
    for (std::uint32_t g = 0; g < grid.ng; ++g)
        for (std::uint32_t i = 0; i < grid.ni; ++i)
            if (table.weights[i + std::size_t{grid.ni} * g] > 0) norm += std::pow(original(grid.x(i), grid.gm(g)), 2);
    for (std::size_t k = 0; k < forms.size(); ++k) {
        progress.throw_if_cancelled("visibility");
        TfExportLoss loss;
        loss.format = kTfExportFormats[k];
        double err = 0;
        for (std::uint32_t g = 0; g < grid.ng; ++g)
            for (std::uint32_t i = 0; i < grid.ni; ++i)
                if (table.weights[i + std::size_t{grid.ni} * g] > 0)
                    err += std::pow(forms[k].shown(grid.x(i), grid.gm(g)) - original(grid.x(i), grid.gm(g)), 2);
        loss.opacity_l2 = norm > 0 ? std::sqrt(err / norm) : std::sqrt(err);
        const auto seen = gv.compute(corrected_opacity(visibility_table(forms[k].shown), vp.step)).distribution();
        loss.js_divergence = js_divergence(seen, q);
        loss.js_to_original = js_divergence(seen, original_vis);
        r.formats.push_back(loss);
        progress.report("visibility", double(k + 1) / forms.size());
    }
    r.keeps_most = std::min_element(r.formats.begin(), r.formats.end(), [](const auto& a, const auto& b) { return a.js_to_original < b.js_to_original; })->format;
    const std::size_t chosen = static_cast<std::size_t>(std::find(std::begin(kTfExportFormats), std::end(kTfExportFormats), params.format) - std::begin(kTfExportFormats));
    r.loss = r.formats[chosen];
    r.files = forms[chosen].files;
    r.niivue_gradient_exponent = forms[chosen].gamma;
    r.exact_functions = forms[chosen].exact;
    return r;
}

std::filesystem::path exported_path(const std::filesystem::path& out, const ExportedFile& file) {
    if (file.suffix.empty()) return out;
    return out.parent_path() / (out.stem().string() + file.suffix);
}

void write_exported_files(const TfExportResult& result, const std::filesystem::path& out) {
    const auto& files = result.files;
    for (const auto& f : files) {
        std::error_code ec;
        if (std::filesystem::is_directory(exported_path(out, f), ec)) throw UsageError(exported_path(out, f).string() + " is a folder");
    }
    for (const auto& f : files) write_file_atomically(exported_path(out, f), f.text);
}

}  // namespace vistf
