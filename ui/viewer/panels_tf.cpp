// The transfer-function tab (presets, files, the editor, Export...) and the auto-TF tab.
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iterator>

#include <imgui.h>

#include "engine/io/payload.hpp"
#include "engine/render/camera.hpp"
#include "engine/tf/presets.hpp"
#include "ui/viewer/panel_widgets.hpp"
#include "ui/viewer/scene.hpp"

namespace vistf::viewer {

namespace {

// The editor: new 2-D widgets or a 1-D curve, the canvas (drawn by the app: the log IGM
// histogram with the TF and the widgets over it) taking clicks and drags, and the selected
// widget's or point's numbers.
void tf_editor_section(ViewerState& state, Requests& req, const PanelFacts& facts) {
    TfEditor& ed = state.editor;
    ImGui::Separator();
    if (ImGui::Button("new 2-D")) {
        start_widgets(ed);
        add_widget(ed, {TfWidget::Shape::gaussian, {0.6, 0.4}, {0.06, 0.15}, {1.0f, 0.8f, 0.6f, 0.6f}});
        req.tf_edited = true;
    }
    ImGui::SameLine();
    if (ImGui::Button("new 1-D curve")) {
        start_curve(ed);
        req.tf_edited = true;
    }
    if (ed.mode == TfEditor::Mode::none) {
        wrapped_text("This TF is bins only (no widgets or curve): start a new one to edit it by hand.");
        return;
    }
    if (ed.mode == TfEditor::Mode::widgets) {
        ImGui::SameLine();
        if (ImGui::Button("+ box")) {
            add_widget(ed, {TfWidget::Shape::rectangle, {0.5, 0.5}, {0.05, 0.3}, {0.9f, 0.9f, 1.0f, 0.4f}});
            req.tf_edited = true;
        }
        ImGui::SameLine();
        if (ImGui::Button("+ gauss")) {
            add_widget(ed, {TfWidget::Shape::gaussian, {0.5, 0.5}, {0.05, 0.15}, {1.0f, 0.7f, 0.5f, 0.6f}});
            req.tf_edited = true;
        }
    }
    wrapped_hint(ed.mode == TfEditor::Mode::widgets ? "intensity ->, gradient magnitude up; drag to move, corner to resize"
                                                    : "intensity ->, opacity up; drag points, click to add");
    const float w = ImGui::GetContentRegionAvail().x, h = 200;
    const ImVec2 at = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("canvas", ImVec2(w, h));
    state.tf_canvas = {static_cast<int>(at.x), static_cast<int>(at.y), static_cast<int>(w), static_cast<int>(h)};
    picture_callback(facts.pictures, PictureSlot::tf_canvas);
    const ImGuiIO& io = ImGui::GetIO();
    auto normalised = [&](ImVec2 m) { return std::array<double, 2>{(m.x - at.x) / w, 1.0 - (m.y - at.y) / h}; };
    if (ImGui::IsItemHovered() && facts.scene && facts.scene->has_volume()) {
        // What the pointer is over, in the volume's units: the TF's intensity domain across,
        // gradient magnitude (widgets) or opacity (curve) up.
        const TransferFunction& tf = facts.scene->tf();
        const VolumeRenderData& d = facts.scene->render_data();
        const auto domain = tf.intensity_domain.value_or(std::array<double, 2>{d.range.min, d.range.max});
        const auto n = normalised(io.MousePos);
        const double value = domain[0] + std::clamp(n[0], 0.0, 1.0) * (domain[1] - domain[0]), up = std::clamp(n[1], 0.0, 1.0);
        if (ed.mode == TfEditor::Mode::widgets) ImGui::SetTooltip("intensity %.4g, gradient %.4g /mm", value, up * tf.gradient_max.value_or(d.gradient_max));
        else ImGui::SetTooltip("intensity %.4g, opacity %.2f", value, up);
    }
    if (ImGui::IsItemClicked(ImGuiMouseButton_Left)) {
        const auto n = normalised(io.MousePos);
        const std::size_t points = ed.curve.size();
        click(ed, n[0], n[1]);
        req.tf_edited |= ed.curve.size() != points;
    }
    if (ImGui::IsItemActive() && (io.MouseDelta.x != 0 || io.MouseDelta.y != 0)) {
        const auto from = normalised(ImVec2(io.MousePos.x - io.MouseDelta.x, io.MousePos.y - io.MouseDelta.y)), to = normalised(io.MousePos);
        req.tf_edited |= drag(ed, from[0], from[1], to[0], to[1]);
    }
    if (ed.selected < 0) {
        if (facts.scene && facts.scene->has_volume()) wrapped_hint("click a widget or point to edit its colour and size");
        return;
    }
    if (ed.mode == TfEditor::Mode::widgets && ed.selected < static_cast<int>(ed.widgets.size())) {
        TfWidget& wd = ed.widgets[static_cast<std::size_t>(ed.selected)];
        float c[2] = {static_cast<float>(wd.centre[0]), static_cast<float>(wd.centre[1])};
        float sz[2] = {static_cast<float>(wd.half_size[0]), static_cast<float>(wd.half_size[1])};
        if (ImGui::ColorEdit4("colour", wd.rgba.data(), ImGuiColorEditFlags_Float)) req.tf_edited = true;
        if (ImGui::SliderFloat2("centre", c, 0, 1)) {
            wd.centre = {c[0], c[1]};
            req.tf_edited = true;
        }
        if (ImGui::SliderFloat2(wd.shape == TfWidget::Shape::gaussian ? "sigma" : "half size", sz, 0.005f, 1)) {
            wd.half_size = {sz[0], sz[1]};
            req.tf_edited = true;
        }
    } else if (ed.mode == TfEditor::Mode::curve && ed.selected < static_cast<int>(ed.curve.size())) {
        if (ImGui::ColorEdit4("colour", ed.curve[static_cast<std::size_t>(ed.selected)].rgba.data(), ImGuiColorEditFlags_Float)) req.tf_edited = true;
    }
    if (ImGui::Button("delete")) {
        remove_selected(ed);
        req.tf_edited = true;
    }
}

// Export...: the TF in use written for another tool (the CLI's `vistf tf export`), with what
// each tool's form of it loses on this volume. The export runs as a job; its table stays
// until the next one lands.
void tf_export_section(ViewerState& state, Requests& req, const PanelFacts& facts) {
    ImGui::Separator();
    if (facts.tf_export.running) ImGui::SetNextItemOpen(true);
    if (!ImGui::CollapsingHeader("Export...")) return;
    TfExportSettings& s = state.tf_export;
    refresh_default_path(s, facts.scene ? facts.scene->path() : std::string());
    if (ImGui::BeginCombo("format", name_of(format_of(s)))) {
        for (int i = 0; i < static_cast<int>(std::size(kTfExportFormats)); ++i) {
            const TfExportFormat f = kTfExportFormats[i];
            if (ImGui::Selectable(name_of(f), i == s.format)) s.format = i;
            ImGui::SameLine(110);
            ImGui::TextDisabled("%s", form_of(f));
        }
        ImGui::EndCombo();
    }
    wrapped_hint(std::string("the tool renders it as: ") + form_of(format_of(s)));
    // The path fills the row up to its "default" button; a long one shows its end.
    const ImGuiStyle& style = ImGui::GetStyle();
    if (path_field("file", s.path, style.ItemSpacing.x + ImGui::CalcTextSize("default").x + 2 * style.FramePadding.x)) s.path_edited = true;
    ImGui::SameLine();
    if (ImGui::SmallButton("default")) s.path_edited = false, s.path_made_for.clear();
    if (facts.tf_export.running) {
        if (job_progress(facts.tf_export, true)) req.cancel_export = true;
    } else if (ImGui::Button("Export")) {
        req.export_tf = Requests::ExportTf{format_of(s), s.path};
    }
    if (!facts.last_export) return;
    const TfExportResult* r = &facts.last_export->result;
    if (ImGui::BeginTable("export loss", 3, ImGuiTableFlags_Borders | ImGuiTableFlags_SizingStretchProp)) {
        ImGui::TableSetupColumn("format");
        ImGui::TableSetupColumn("opacity L2");
        ImGui::TableSetupColumn("D_JS");
        ImGui::TableHeadersRow();
        for (const TfExportLoss& l : r->formats) {
            ImGui::TableNextRow();
            if (l.format == r->format) ImGui::TableSetBgColor(ImGuiTableBgTarget_RowBg0, ImGui::GetColorU32(ImVec4(0.2f, 0.35f, 0.6f, 0.6f)));
            ImGui::TableNextColumn();
            ImGui::Text("%s%s", name_of(l.format), l.format == r->keeps_most ? " *" : "");
            ImGui::TableNextColumn();
            ImGui::Text("%.4g", l.opacity_l2);
            ImGui::TableNextColumn();
            ImGui::Text("%.4g", l.js_divergence);
        }
        ImGui::EndTable();
    }
    wrapped_hint("highlighted: exported; * keeps the most");
    // What D_JS is measured to, in words, then the TF's own D_JS on a row of its own.
    wrapped_text("D_JS to " + r->target);
    ImGui::Text("D_JS of the TF itself: %.4f", r->js_divergence_original);
    if (r->niivue_gradient_exponent) ImGui::Text("niivue: nv.setGradientOpacity(%.2f)", *r->niivue_gradient_exponent);
    for (const auto& w : facts.last_export->written) wrapped_text("wrote " + w);
}

}  // namespace

void tf_section(ViewerState& state, Requests& req, const PanelFacts& facts) {
    static const std::vector<std::string> names = preset_names();
    if (!names.empty()) {
        // Shows what is in use: a preset's name, "auto TF", or the file it came from.
        if (ImGui::BeginCombo("preset", state.tf_label.c_str())) {
            for (const auto& n : names)
                if (ImGui::Selectable(n.c_str(), n == state.tf_label)) req.preset = n;
            ImGui::EndCombo();
        }
    }
    path_field("TF file", state.tf_path);
    if (ImGui::Button("Load") && !state.tf_path.empty()) req.load_tf = state.tf_path;
    ImGui::SameLine();
    if (ImGui::Button("Save") && !state.tf_path.empty()) req.save_tf = state.tf_path;
    if (!facts.scene) return;
    const TransferFunction& tf = facts.scene->tf();
    if (tf.rgba.empty()) return;
    ImGui::Text("%s TF, %u x %u bins", tf.is_2d() ? "2-D" : "1-D", tf.intensity_bins, tf.gradient_bins);
    if (tf.provenance.contains("method") && tf.provenance["method"].is_string())
        ImGui::Text("made by %s", tf.provenance["method"].get<std::string>().c_str());
    tf_editor_section(state, req, facts);
    tf_export_section(state, req, facts);
}

void auto_tf_section(ViewerState& state, Requests& req, const PanelFacts& facts) {
    AutoTfSettings& s = state.auto_tf;
    ImGui::Combo("target", &s.target, kAutoTfTargets, IM_ARRAYSIZE(kAutoTfTargets));
    // The thesis's interface (section 3.4): two sliders in the user's terms.
    float threshold = static_cast<float>(s.threshold);
    if (slider(req, "scale of visible structures", &threshold, "threshold", "%.1e", ImGuiSliderFlags_Logarithmic))
        s.threshold = threshold;
    ImGui::Checkbox("tissue type", &s.use_prior);
    if (s.use_prior) {
        float pi = static_cast<float>(s.prior_intensity), ps = static_cast<float>(s.prior_sigma);
        if (slider(req, "intensity", &pi, "prior-intensity", "%.0f")) s.prior_intensity = pi;
        if (slider(req, "width", &ps, "prior-sigma", "%.0f")) s.prior_sigma = ps;
    }
    slider(req, "iterations", &s.iterations, "iterations");
    ImGui::Checkbox("raise the opacity level as far as D_JS allows", &s.raise_opacity);
    const bool running = facts.auto_tf.running;
    if (!running) {
        if (ImGui::Button("Run auto TF")) req.run_auto_tf = true;
        ImGui::SameLine();
        if (ImGui::Button("Compare the six targets")) req.run_comparison = true;
    } else {
        if (job_progress(facts.auto_tf, true)) req.cancel_auto_tf = true;
    }
    const std::vector<double>& js = running ? facts.running_js : facts.last_js;
    if (!js.empty()) {
        std::vector<float> f(js.begin(), js.end());
        char overlay[64];
        std::snprintf(overlay, sizeof overlay, "D_JS %.4f -> %.4f", js.front(), js.back());
        ImGui::PlotLines("D_JS", f.data(), static_cast<int>(f.size()), 0, overlay, 0.0f, FLT_MAX, ImVec2(0, 70));
    }
    if (!facts.variants.empty()) {
        wrapped_text("Fig. 3.4's variants (D_JS of what each shows, to the int target):");
        for (const auto& [target, variant_js] : facts.variants) {
            ImGui::PushID(target.c_str());
            if (ImGui::SmallButton("use")) req.use_variant = target;
            ImGui::SameLine();
            ImGui::Text("%-9s %.4f", target.c_str(), variant_js);
            ImGui::PopID();
        }
        const float w = std::min(ImGui::GetContentRegionAvail().x, static_cast<float>(facts.comparison_width));
        const float h = w * facts.comparison_height / std::max(facts.comparison_width, 1);
        const ImVec2 at = ImGui::GetCursorScreenPos();
        ImGui::Dummy(ImVec2(w, h));
        state.comparison_image = {static_cast<int>(at.x), static_cast<int>(at.y), static_cast<int>(w), static_cast<int>(h)};
        picture_callback(facts.pictures, PictureSlot::comparison);
    }
    if (facts.has_histogram_image) {
        ImGui::TextUnformatted("segmented IGM histogram (gradient upwards)");
        const float w = std::min(ImGui::GetContentRegionAvail().x, static_cast<float>(facts.histogram_width));
        const float h = w * facts.histogram_height / std::max(facts.histogram_width, 1);
        if (w + 0.5f < facts.histogram_width)
            state.clipped.push_back("the segmented IGM histogram shrunk to " + std::to_string(static_cast<int>(100 * w / facts.histogram_width)) + " %, its labels with it");
        const ImVec2 at = ImGui::GetCursorScreenPos();
        ImGui::Dummy(ImVec2(w, h));
        state.histogram_image = {static_cast<int>(at.x), static_cast<int>(at.y), static_cast<int>(w), static_cast<int>(h)};
        picture_callback(facts.pictures, PictureSlot::histogram);
    }
}

}  // namespace vistf::viewer
