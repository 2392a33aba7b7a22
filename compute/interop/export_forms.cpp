#include "compute/interop/export_forms.hpp"

#include <algorithm>
#include <cmath>

#include "engine/tf/interop/niivue_colormap.hpp"
#include "engine/tf/interop/paraview_preset.hpp"
#include "engine/tf/interop/slicer_files.hpp"
#include "engine/tf/interop/vtk_table.hpp"

namespace vistf {

std::uint32_t TfGrid::bin_x(double v) const { return static_cast<std::uint32_t>(std::clamp((v - x0) / (x1 - x0) * ni, 0.0, double(ni - 1))); }
std::uint32_t TfGrid::bin_g(double v) const { return static_cast<std::uint32_t>(std::clamp(v / gmax * ng, 0.0, double(ng - 1))); }

namespace {

// Gradient positions go out per mean voxel spacing, VTK's unit (separable_tf.hpp).
SeparableTf separable_of(const FormInputs& in, const std::vector<double>& scalar, const std::vector<double>& gradient) {
    SeparableTf s;
    s.name = in.params.name;
    for (std::uint32_t i = 0; i < in.grid.ni; ++i) {
        s.scalar_opacity.push_back({in.grid.x(i), scalar[i]});
        s.color.push_back({in.grid.x(i), in.colour[i]});
    }
    if (in.grid.ng > 1)  // `gradient` is empty for the 1-D forms
        for (std::uint32_t g = 0; g < gradient.size(); ++g) s.gradient_opacity.push_back({in.grid.gm(g) * in.mean_spacing_mm, gradient[g]});
    s.opacity_unit_mm = in.unit_mm;
    return s;
}

// As vistf renders an imported separable TF: the product s t corrected for the unit
// distance. VTK corrects s alone and multiplies by t per sample; the two agree where t is
// 0 or 1 (README, "TFs in other tools").
ShownOpacity shown_separable(const SeparableTf& s, const FormInputs& in) {
    return [s, reference = in.reference_mm, mean = in.mean_spacing_mm](double x, double gm) {
        const double t = s.gradient_opacity.empty() ? 1.0 : evaluate(s.gradient_opacity, gm * mean);
        const double a = std::clamp(evaluate(s.scalar_opacity, x) * t, 0.0, 1.0);
        return opacity_for_length(a, s.opacity_unit_mm.value_or(reference), reference);
    };
}

ExportForm slicer_form(TfExportFormat f, const FormInputs& in, bool with_files) {
    ExportForm out;
    SeparableTf s;
    if (in.imported && in.imported->format.rfind("slicer", 0) == 0) {
        s = in.imported->functions;
        out.exact = true;
    } else {
        const auto fit = fit_separable(in.table);
        s = separable_of(in, fit.scalar, fit.gradient);
    }
    s.name = in.params.name;
    if (with_files) out.files = {{"", f == TfExportFormat::slicer_vp ? write_slicer_vp(s) : write_slicer_vp_json(s)}};
    out.shown = shown_separable(s, in);
    return out;
}

ExportForm paraview_form(const FormInputs& in, bool with_files) {
    ExportForm out;
    SeparableTf s;
    if (in.imported && in.imported->format == "paraview") {
        s = in.imported->functions;
        out.exact = true;
    } else {
        s = with_opacity_unit(separable_of(in, fit_one_d(in.table), {}), 1.0);
        s.gradient_opacity.clear();
    }
    s.name = in.params.name;
    if (with_files) out.files = {{"", write_paraview_preset(s)}};
    out.shown = shown_separable(s, in);
    return out;
}

ExportForm vtk_form(const FormInputs& in, bool with_files) {
    VtkTable2D t;
    t.width = in.params.vtk_width;
    t.height = in.params.vtk_height;
    t.data_min = in.data.min;
    t.data_max = in.data.max;
    t.sample_distance_mm = in.params.visibility.step * in.reference_mm;  // vistf's own step
    const double top_mm = t.gradient_top() / in.mean_spacing_mm;          // VTK's axis, per mm
    t.rgba.resize(std::size_t{t.width} * t.height * 4);
    for (std::uint32_t v = 0; v < t.height; ++v)
        for (std::uint32_t u = 0; u < t.width; ++u) {
            const double x = t.data_min + (u + 0.5) / t.width * (t.data_max - t.data_min);
            const auto& c = in.tf.rgba[in.grid.bin(x, (v + 0.5) / t.height * top_mm)];
            float* texel = &t.rgba[4 * (u + std::size_t{t.width} * v)];
            std::copy(c.begin(), c.begin() + 3, texel);
            texel[3] = static_cast<float>(opacity_for_length(c[3], in.unit_mm, t.sample_distance_mm));
        }
    ExportForm out;
    if (with_files) out.files = {{"", write_vtk_table_vti(t)}, {script_suffix_of(TfExportFormat::vtk), vtk_apply_script(in.params.file_name, t)}};
    std::vector<float> alpha(std::size_t{t.width} * t.height);
    for (std::size_t k = 0; k < alpha.size(); ++k) alpha[k] = t.rgba[4 * k + 3];
    out.shown = [alpha = std::move(alpha), w = t.width, h = t.height, lo = t.data_min, hi = t.data_max, top_mm, d = t.sample_distance_mm,
                 reference = in.reference_mm](double x, double gm) {
        const auto u = static_cast<std::size_t>(std::clamp(hi > lo ? (x - lo) / (hi - lo) * w : 0.0, 0.0, w - 1.0));
        const auto v = static_cast<std::size_t>(std::clamp(gm / top_mm * h, 0.0, h - 1.0));
        return opacity_for_length(alpha[u + w * v], d, reference);
    };
    return out;
}

ExportForm niivue_form(const FormInputs& in, bool with_files) {
    const auto fit = fit_gradient_power(in.table);
    NiivueColormap c;
    c.min = in.grid.x0;
    c.max = in.grid.x1;
    auto byte = [](double v) { return static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255)); };
    for (int k = 0; k < 256; ++k) {
        const std::uint32_t i = in.grid.bin_x(in.grid.x0 + k * (in.grid.x1 - in.grid.x0) / 255.0);
        c.index.push_back(k);
        c.r.push_back(byte(in.colour[i][0]));
        c.g.push_back(byte(in.colour[i][1]));
        c.b.push_back(byte(in.colour[i][2]));
        // niivue's opacities carry no length: they are written per vistf's reference length,
        // in 1/255 steps (which faint opacities lose).
        c.a.push_back(byte(opacity_for_length(fit.scalar[i], in.unit_mm, in.reference_mm)));
    }
    ExportForm out;
    out.niivue_exponent = fit.exponent;
    if (with_files) {
        out.files = {{"", write_niivue_colormap(c)}};
        out.files.push_back({script_suffix_of(TfExportFormat::niivue), niivue_apply_script(in.params.file_name, in.params.name, fit.exponent)});
    }
    out.shown = [a = c.a, grid = in.grid, gamma = fit.exponent](double x, double gm) {
        const int k = static_cast<int>(std::lround(std::clamp((x - grid.x0) / (grid.x1 - grid.x0), 0.0, 1.0) * 255));
        return std::clamp(a[k] / 255.0 * power_factor(gamma, gm / grid.gmax), 0.0, 1.0);
    };
    return out;
}

}  // namespace

ExportForm export_form(TfExportFormat format, const FormInputs& in, bool with_files) {
    switch (format) {
        case TfExportFormat::slicer_vp:
        case TfExportFormat::slicer_json: return slicer_form(format, in, with_files);
        case TfExportFormat::paraview: return paraview_form(in, with_files);
        case TfExportFormat::vtk: return vtk_form(in, with_files);
        case TfExportFormat::niivue: return niivue_form(in, with_files);
    }
    return {};
}

ShownOpacity shown_original(const FormInputs& in) {
    return [&in](double x, double gm) { return opacity_for_length(in.tf.rgba[in.grid.bin(x, gm)][3], in.unit_mm, in.reference_mm); };
}

}  // namespace vistf
