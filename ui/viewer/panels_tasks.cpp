// The tabs of the rule-enhanced TF and of attention (the clusters tab: panels_clusters.cpp).
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <imgui.h>

#include "engine/io/payload.hpp"
#include "engine/render/camera.hpp"
#include "engine/tf/presets.hpp"
#include "ui/viewer/panel_widgets.hpp"
#include "ui/viewer/scene.hpp"

namespace vistf::viewer {

// The rule-enhanced TF (Chapter 5): paint the target on a few slices, learn rules from them
// (the GA, with its fitness curve), and enhance the opacity of what they find by k (eq. 5.3);
// rule sets saved and loaded as templates.
void rules_section(ViewerState& state, Requests& req, const PanelFacts& facts) {
    RulesView& rv = state.rules;
    if (!facts.scene || !facts.scene->has_volume()) {
        wrapped_text("Open a volume, then paint the structure you want on a slice or two: rules learned from them find it in the whole volume.");
        return;
    }
    state.rules_tab_open = true;
    static const char* const axes[] = {"x (sagittal)", "y (coronal)", "z (axial)"};
    int axis = rv.axis;
    if (ImGui::Combo("slices across", &axis, axes, 3) && axis != rv.axis) {
        set_axis(rv, axis);
        req.rules_painted = true;
    }
    wrapped_text(printed("Paint the target with the left button on the %s slice view below (shift: erase).", axes[rv.axis]));
    const auto& dims = facts.scene->volume().dims;
    if (ImGui::SliderInt("slice", &state.slice[rv.axis], 0, static_cast<int>(dims[static_cast<std::size_t>(rv.axis)]) - 1)) req.slices_changed = true;
    float brush = static_cast<float>(rv.brush);
    if (slider(req, "brush (voxels)", &brush, "rules-brush", "%.1f")) rv.brush = brush;
    ImGui::Checkbox("erase", &rv.erase);
    ImGui::SameLine();
    if (ImGui::Button("clear")) {
        set_axis(rv, rv.axis);
        req.rules_painted = true;
    }
    std::string painted;
    for (const auto k : rv.slices) painted += (painted.empty() ? "" : ", ") + std::to_string(k);
    wrapped_text("labelled slices: " + (painted.empty() ? std::string("none yet") : painted));
    ImGui::InputInt("GA seed", &rv.seed);
    rv.seed = std::clamp(rv.seed, static_cast<int>(setting_range("rules-seed").min), static_cast<int>(setting_range("rules-seed").max));
    const bool running = facts.rules.running;
    if (!running) {
        if (ImGui::Button("Learn rules")) req.learn_rules = true;
    } else {
        if (job_progress(facts.rules, true)) req.cancel_rules = true;
    }
    if (!rv.fitness_curve.empty()) {
        std::vector<float> f(rv.fitness_curve.begin(), rv.fitness_curve.end());
        char overlay[64];
        std::snprintf(overlay, sizeof overlay, "best fitness %.3f", rv.fitness_curve.back());
        ImGui::PlotLines("fitness", f.data(), static_cast<int>(f.size()), 0, overlay, FLT_MAX, FLT_MAX, ImVec2(0, 60));
    }
    if (rv.rules) {
        ImGui::Text("%zu rules (fitness %.3f)%s", rv.rules->rules.size(), rv.rules->fitness, rv.fitness_curve.empty() ? ", from a template" : "");
        for (const auto& w : rv.warnings) {
            wrapped_text("warning: " + w, ImVec4(1.0f, 0.75f, 0.3f, 1.0f));
        }
        if (!rv.fitness_curve.empty()) ImGui::Text("Dice on the labelled slices %.3f", rv.learning_dice);
        const RuleSpace space = rv.rules->space();
        for (std::size_t i = 0; i < rv.rules->rules.size() && i < 4; ++i) wrapped_hint(rule_text(space, rv.rules->rules[i]));
        if (rv.rules->rules.size() > 4) ImGui::TextDisabled("... and %zu more", rv.rules->rules.size() - 4);
        ImGui::Text("they find %zu voxels", rv.found_voxels);
        req.rules_changed |= ImGui::Checkbox("enhance the 3-D view", &rv.active);
        float k = static_cast<float>(rv.k), context = static_cast<float>(rv.context);
        if (slider(req, "k", &k, "rules-k", "%.2f")) {
            rv.k = k;
            rv.active = true;  // moving k shows what it enhances
        }
        if (slider(req, "surroundings", &context, "rules-context", "%.2f")) {
            rv.context = context;
            rv.active = true;
        }
    }
    path_field("template", rv.template_path);
    if (ImGui::Button("Save rules") && !rv.template_path.empty()) req.save_rules = rv.template_path;
    ImGui::SameLine();
    if (ImGui::Button("Load and apply") && !rv.template_path.empty() && !running) req.load_rules = rv.template_path;
}

// Fixation recordings on a stimulus: the image that was shown (a screenshot of a rendering)
// or the 3-D view as it is; the fixation map over it, the AOIs, ap per AOI and Q.
void attention_section(ViewerState& state, Requests& req, const PanelFacts& facts) {
    AttentionView& av = state.attention;
    wrapped_text("Where people looked: eye-tracking fixations (EyeLink ASC or CSV) on a stimulus, the fixation map, "
                 "the attention percentage per area of interest (eq. 6.1) and Q (eq. 6.2).");
    ImGui::TextUnformatted("fixation files:");
    for (std::size_t i = 0; i < av.fixation_files.size(); ++i) {
        ImGui::PushID(static_cast<int>(i));
        if (ImGui::SmallButton("x")) {
            av.fixation_files.erase(av.fixation_files.begin() + static_cast<std::ptrdiff_t>(i));
            ImGui::PopID();
            break;
        }
        ImGui::SameLine();
        ImGui::TextUnformatted(std::filesystem::path(av.fixation_files[i]).filename().string().c_str());
        ImGui::PopID();
    }
    const ImGuiStyle& style = ImGui::GetStyle();
    path_field("file", av.new_file, style.ItemSpacing.x + ImGui::CalcTextSize("add").x + 2 * style.FramePadding.x);
    ImGui::SameLine();
    if (ImGui::Button("add") && !av.new_file.empty()) {
        av.fixation_files.push_back(av.new_file);
        av.new_file.clear();
    }
    path_field("image shown", av.image_path);
    ImGui::TextDisabled("empty: the 3-D view as it is now");
    path_field("AOI file", av.aoi_path);
    input_text(state, "stimulus name", av.stimulus);
    input_text(state, "stimulus message", av.stimulus_msg);
    ImGui::Combo("eye", &av.eye, kEyeChoices, IM_ARRAYSIZE(kEyeChoices));
    float cutoff = static_cast<float>(av.cutoff);
    if (slider(req, "cut-off (cycles)", &cutoff, "cutoff", "%.1f", ImGuiSliderFlags_Logarithmic)) av.cutoff = cutoff;
    ImGui::Checkbox("weight by duration", &av.duration_weighting);
    if (facts.attention.running) {
        if (job_progress(facts.attention, true)) req.cancel_attention = true;
    } else if (ImGui::Button("Analyse")) {
        req.run_attention = true;
    }
    if (!av.result) return;
    ImGui::Checkbox("show over the 3-D view", &av.show);
    // The overlay's colour scale: the normalised fixation map, 0 (blue) to 1 (red).
    const ImVec2 at = ImGui::GetCursorScreenPos();
    const float w = 190, h = 12;
    ImDrawList* dl = ImGui::GetWindowDrawList();
    for (int i = 0; i < 64; ++i) {
        const auto c = attention::jet((i + 0.5) / 64);
        dl->AddRectFilled(ImVec2(at.x + w * i / 64, at.y), ImVec2(at.x + w * (i + 1) / 64 + 1, at.y + h),
                          ImGui::ColorConvertFloat4ToU32(ImVec4(c[0], c[1], c[2], 1)));
    }
    ImGui::Dummy(ImVec2(w, h));
    ImGui::SameLine();
    ImGui::TextUnformatted("fixation map 0 .. 1");
    const auto& r = *av.result;
    ImGui::Text("%zu of %zu fixations used, %zu participants", r.fixations.total.used, r.fixations.total.read, r.fixations.participants.size());
    if (!r.quality) {
        ImGui::TextDisabled("add an AOI file for the attention per area and Q");
        return;
    }
    for (const auto& a : r.quality->aois) ImGui::Text("%-16s importance %5.2f  ap %6.2f %%", a.name.c_str(), a.importance, a.ap);
    ImGui::Text("%-16s                   %6.2f %%", "(outside)", r.quality->ap_outside);
    ImGui::Text("Q = %.4f", r.quality->quality);
}

}  // namespace vistf::viewer
