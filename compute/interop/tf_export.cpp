#include "compute/interop/tf_export.hpp"

#include <algorithm>
#include <cmath>

#include <fstream>
#include <stdexcept>

#include <unistd.h>

#include "compute/autotf/auto_tf.hpp"
#include "compute/autotf/optimize.hpp"
#include "compute/autotf/target.hpp"
#include "compute/histogram/igm_histogram.hpp"
#include "compute/interop/export_forms.hpp"
#include "compute/visibility/visibility_bins.hpp"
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

const char* script_suffix_of(TfExportFormat f) {
    return f == TfExportFormat::vtk ? "_apply.py" : f == TfExportFormat::niivue ? "_apply.js" : nullptr;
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

// Voxels per bin of the TF's own grid, from a histogram of the volume fine enough that each
// of the TF's bins inside the volume's range gets at least two of its bins.
std::vector<double> voxels_per_bin(const DeviceVolume& volume, const TfGrid& grid, std::vector<double>* gradient_voxels = nullptr) {
    const VolumeRenderData& vol = volume.data();
    const double span = vol.range.max - vol.range.min;
    const double inside = span > 0 ? std::min(1.0, span / (grid.x1 - grid.x0)) : 1.0;
    const int fine_i = static_cast<int>(std::clamp(std::ceil(2.0 * grid.ni * inside), 1024.0, 4096.0));
    const int fine_g = static_cast<int>(std::clamp(std::ceil(2.0 * grid.ng * std::min(1.0, vol.gradient_max / grid.gmax)), 256.0, 1024.0));
    const IgmHistogram fine = igm_histogram_gpu(volume, fine_i, fine_g);
    std::vector<double> weights(std::size_t{grid.ni} * grid.ng, 0.0);
    if (gradient_voxels) gradient_voxels->assign(fine_g, 0.0);
    for (int g = 0; g < fine_g; ++g)
        for (int i = 0; i < fine_i; ++i) {
            const double n = fine.counts[i + std::size_t(fine_i) * g];
            if (n <= 0) continue;
            weights[grid.bin(vol.range.min + (i + 0.5) / fine_i * span, (g + 0.5) / fine_g * vol.gradient_max)] += n;
            if (gradient_voxels) (*gradient_voxels)[g] += n;
        }
    return weights;
}

// The share of voxels whose gradient the TF tells apart (below its gradient maximum) and
// VTK's 2-D axis does not (above 0.25 x the range per mean voxel spacing).
double vtk_clamped_share(const std::vector<double>& gradient_voxels, const VolumeRenderData& vol, const TfGrid& grid, double mean_spacing) {
    if (grid.ng <= 1) return 0;  // a 1-D TF: gradients do not matter
    const double top_mm = 0.25 * (vol.range.max - vol.range.min) / mean_spacing;
    double all = 0, lost = 0;
    for (std::size_t g = 0; g < gradient_voxels.size(); ++g) {
        const double gm = (g + 0.5) / gradient_voxels.size() * vol.gradient_max;
        all += gradient_voxels[g];
        if (gm > top_mm && gm < grid.gmax) lost += gradient_voxels[g];
    }
    return all > 0 ? lost / all : 0;
}

// Per bin of the visibility grid (over the volume's range and gradient maximum), the opacity
// a form shows, corrected for the sampling step as the visibility kernels take it.
std::vector<float> visibility_table(const ShownOpacity& shown, const VolumeRenderData& vol, const VisibilityParams& vp) {
    std::vector<float> a(std::size_t{vp.intensity_bins} * vp.gradient_bins);
    const double span = vol.range.max - vol.range.min;
    for (std::uint32_t g = 0; g < vp.gradient_bins; ++g)
        for (std::uint32_t i = 0; i < vp.intensity_bins; ++i)
            a[i + std::size_t{vp.intensity_bins} * g] =
                static_cast<float>(shown(vol.range.min + (i + 0.5) / vp.intensity_bins * span, (g + 0.5) / vp.gradient_bins * vol.gradient_max));
    return corrected_opacity(a, vp.step);
}

double relative_l2(const ShownOpacity& form, const ShownOpacity& original, const FormInputs& in) {
    double err = 0, norm = 0;
    for (std::uint32_t g = 0; g < in.grid.ng; ++g)
        for (std::uint32_t i = 0; i < in.grid.ni; ++i) {
            if (!(in.table.weights[i + std::size_t{in.grid.ni} * g] > 0)) continue;
            const double o = original(in.grid.x(i), in.grid.gm(g));
            err += std::pow(form(in.grid.x(i), in.grid.gm(g)) - o, 2);
            norm += o * o;
        }
    return norm > 0 ? std::sqrt(err / norm) : std::sqrt(err);
}

}  // namespace

const TfExportLoss& TfExportResult::loss() const {
    for (const auto& l : formats)
        if (l.format == format) return l;
    throw std::logic_error("an export result without its own format's loss");
}

std::string export_format_names() {
    std::string s;
    for (auto f : kTfExportFormats) s += std::string(s.empty() ? "" : ", ") + name_of(f);
    return s;
}

std::string provenance_volume(const TransferFunction* tf) {
    const std::optional<std::string> named = tf ? provenance_input(*tf) : std::nullopt;
    if (!named)
        throw OptionError(std::string("tf export needs {volume=}: the volume the TF is for (its range, spacing and gradients give the axes and the loss); ") +
                          (tf ? "this TF's provenance names no volume file (it was designed on a volume in memory, or made elsewhere)" : "a preset names none"));
    std::error_code ec;
    if (!std::filesystem::exists(*named, ec))
        throw OptionError("the TF's provenance names its volume " + literal_in_option_words(*named) + ", which is not there (from this folder); give {volume=}");
    return *named;
}

TfExportParams export_params_for(const std::filesystem::path& out, TfExportFormat format) {
    TfExportParams p;
    p.format = format;
    p.file_name = out.filename().string();
    std::string stem = out.stem().string();
    if (stem.size() > 3 && stem.ends_with(".vp")) stem.resize(stem.size() - 3);  // x.vp.json -> x
    p.name = stem.empty() ? "vistf" : stem;
    return p;
}

TfExportResult export_tf(const DeviceVolume& volume, const TransferFunction& tf_in, const TfExportParams& params_in, const Progress& progress) {
    TfExportParams params = params_in;
    validate(params);
    const VolumeRenderData& vol = volume.data();
    if (tf_in.rgba.size() != tf_in.bin_count())
        throw InvalidParameter("the transfer function", std::to_string(tf_in.rgba.size()) + " entries", std::to_string(tf_in.bin_count()));
    const TransferFunction tf = pin_domains(gradient_in_mm(tf_in, vol.spacing), vol);
    const double reference = vol.min_spacing(), mean_spacing = (vol.spacing[0] + vol.spacing[1] + vol.spacing[2]) / 3;
    const TfGrid grid{tf.intensity_domain->at(0), tf.intensity_domain->at(1), tf.gradient_max.value_or(vol.gradient_max), tf.intensity_bins, tf.gradient_bins};

    progress.throw_if_cancelled("histogram");
    progress.report("histogram", 0);
    std::vector<double> gradient_voxels;
    FormInputs in{tf,  grid, {tf.intensity_bins, tf.gradient_bins, {}, voxels_per_bin(volume, grid, &gradient_voxels)},
                  opacity_weighted_colour(tf.rgba, tf.intensity_bins, tf.gradient_bins), vol.range, reference, mean_spacing,
                  tf.opacity_unit_mm.value_or(reference), imported_functions(tf_in, vol.spacing), params};
    for (const auto& c : tf.rgba) in.table.alpha.push_back(c[3]);
    progress.report("histogram", 1);

    progress.throw_if_cancelled("fit");
    progress.report("fit", 0);
    std::vector<ExportForm> forms;
    for (auto f : kTfExportFormats) forms.push_back(export_form(f, in, f == params.format));
    progress.report("fit", 1);

    progress.throw_if_cancelled("visibility");
    progress.report("visibility", 0);
    TfExportResult r;
    r.format = params.format;
    for (double w : in.table.weights) r.occupied_bins += w > 0;
    r.vtk_gradient_clamped = vtk_clamped_share(gradient_voxels, vol, grid, mean_spacing);
    // An auto-TF is measured against its own target, seen from its own views.
    const auto target = auto_tf_target_of(tf.provenance);
    VisibilityParams vp = params.visibility;
    if (target && !params.views_given) vp.views = target->views;
    GpuVisibility gv(volume, vp);
    const ShownOpacity original = shown_original(in);
    const auto original_vis = gv.compute(visibility_table(original, vol, vp)).distribution();
    std::vector<double> q = original_vis;
    r.target = "the visibility of the TF itself";
    if (target) {
        const IgmHistogram occurrence = igm_histogram_gpu(volume, static_cast<int>(vp.intensity_bins), static_cast<int>(vp.gradient_bins));
        auto qt = target_visibility(occurrence.counts, vp.intensity_bins, target->params);
        if (std::any_of(qt.begin(), qt.end(), [](double v) { return v > 0; })) {
            q = std::move(qt);
            r.target = "the auto-TF's target visibility (target " + target->target + ", as it was designed)";
        }
    }
    r.js_divergence_original = js_divergence(original_vis, q);
    for (std::size_t k = 0; k < forms.size(); ++k) {
        progress.throw_if_cancelled("visibility");
        TfExportLoss loss;
        loss.format = kTfExportFormats[k];
        loss.opacity_l2 = relative_l2(forms[k].shown, original, in);
        const auto seen = gv.compute(visibility_table(forms[k].shown, vol, vp)).distribution();
        loss.js_divergence = js_divergence(seen, q);
        loss.js_to_original = js_divergence(seen, original_vis);
        r.formats.push_back(loss);
        progress.report("visibility", double(k + 1) / forms.size());
    }
    r.keeps_most = std::min_element(r.formats.begin(), r.formats.end(), [](const auto& a, const auto& b) { return a.js_to_original < b.js_to_original; })->format;
    const auto chosen = static_cast<std::size_t>(std::find(std::begin(kTfExportFormats), std::end(kTfExportFormats), params.format) - std::begin(kTfExportFormats));
    r.files = std::move(forms[chosen].files);
    r.niivue_gradient_exponent = forms[chosen].niivue_exponent;
    if (r.niivue_gradient_exponent) r.niivue_gradient_max = grid.gmax;
    r.exact_functions = forms[chosen].exact;
    return r;
}

nlohmann::json to_json(const TfExportResult& r) {
    nlohmann::json j;
    j["format"] = name_of(r.format);
    j["form"] = form_of(r.format);
    j["opacity_l2"] = r.loss().opacity_l2;
    j["js_divergence"] = r.loss().js_divergence;
    j["js_to_original"] = r.loss().js_to_original;
    j["js_divergence_original"] = r.js_divergence_original;
    j["target"] = r.target;
    j["keeps_most"] = name_of(r.keeps_most);
    j["formats"] = nlohmann::json::array();
    for (const auto& l : r.formats)
        j["formats"].push_back({{"format", name_of(l.format)}, {"form", form_of(l.format)}, {"opacity_l2", l.opacity_l2},
                                {"js_divergence", l.js_divergence}, {"js_to_original", l.js_to_original}});
    j["occupied_bins"] = r.occupied_bins;
    j["exact_functions"] = r.exact_functions;
    j["vtk_gradient_clamped"] = r.vtk_gradient_clamped;
    if (r.niivue_gradient_exponent) {
        j["niivue_gradient_exponent"] = *r.niivue_gradient_exponent;
        j["niivue_gradient_max"] = r.niivue_gradient_max;
    }
    return j;
}

std::filesystem::path exported_path(const std::filesystem::path& out, const ExportedFile& file) {
    if (file.suffix.empty()) return out;
    return out.parent_path() / (out.stem().string() + file.suffix);
}

void write_exported_files(const TfExportResult& result, const std::filesystem::path& out) {
    namespace fs = std::filesystem;
    std::vector<std::pair<fs::path, fs::path>> moves;  // temporary -> final
    auto remove_temporaries = [&] {
        std::error_code ec;
        for (const auto& m : moves) fs::remove(m.first, ec);
    };
    // Every file is written aside first, so that a failure to write leaves every old file as
    // it was (a failure between two renames, which needs the folder to change under us,
    // would leave the first renamed).
    for (const auto& f : result.files) {
        const fs::path path = exported_path(out, f);
        std::error_code ec;
        if (fs::is_directory(path, ec)) {
            remove_temporaries();
            throw UsageError(path.string() + " is a folder");
        }
        const fs::path temporary = path.string() + ".vistf-partial-" + std::to_string(::getpid());
        moves.emplace_back(temporary, path);
        std::ofstream o(temporary, std::ios::binary);
        o << f.text;
        if (!o.flush()) {
            remove_temporaries();
            throw OutputError("cannot write " + path.string());
        }
    }
    for (const auto& [temporary, path] : moves) {
        std::error_code ec;
        fs::rename(temporary, path, ec);
        if (ec) {
            remove_temporaries();
            throw OutputError("cannot write " + path.string() + ": " + ec.message());
        }
    }
}

}  // namespace vistf
