// The tabs of the other methods: clusters (with saved structures), rules and attention.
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

namespace {

// Saved structures: show one, tick several and show them fused (each in its colour), and
// rename or recolour them; edits are written back into the session.
void structures_list(ViewerState& state, Requests& req) {
    ClusterView& cv = state.clusters;
    auto& all = cv.session->structures;
    cv.fuse.resize(all.size(), 0);
    ImGui::TextUnformatted("saved structures (tick to fuse):");
    for (std::size_t i = 0; i < all.size(); ++i) {
        Structure& st = all[i];
        ImGui::PushID(static_cast<int>(i));
        bool fuse = cv.fuse[i] != 0;
        if (ImGui::Checkbox("##fuse", &fuse)) cv.fuse[i] = fuse;
        ImGui::SameLine();
        if (ImGui::SmallButton(st.name.c_str())) req.clusters_changed |= show_structure(cv, st.name);
        ImGui::SameLine();
        std::array<float, 3> rgb = st.rgb;
        float opacity = st.opacity;
        bool restyled = ImGui::ColorEdit3("##colour", rgb.data(), ImGuiColorEditFlags_NoInputs);
        ImGui::SameLine();
        ImGui::SetNextItemWidth(70);
        restyled |= ImGui::SliderFloat("##opacity", &opacity, 0, 1, "%.2f");
        if (restyled) {
            restyle_structure(cv, st.name, rgb, opacity);
            req.structures_edited = req.clusters_changed = true;
        }
        ImGui::SameLine();
        if (ImGui::SmallButton("rename")) {
            try {
                rename_structure(cv, st.name, cv.rename_to);
                req.structures_edited = true;
            } catch (const std::exception& e) {
                state.status = e.what();
                state.status_is_error = true;
            }
        }
        ImGui::PopID();
    }
    input_text(state, "new name", cv.rename_to);
    if (ImGui::Button("show the ticked fused")) {
        const auto names = fuse_selection(cv);
        if (!names.empty()) req.clusters_changed |= show_fused(cv, names);
    }
}

}  // namespace

// A clustering session: the SOM in its clusters' colours (click a neuron to show or hide
// its cluster), the overview's alpha and beta, saved structures, and the cluster list.
void clusters_section(ViewerState& state, Requests& req, const PanelFacts& facts) {
    ClusterView& cv = state.clusters;
    if (!cv.session) {
        wrapped_text("Open a SESSION.json written by `vistf cluster` (file tab, or drop it on the window) to explore its clusters here.");
        return;
    }
    const ClusterSession& s = *cv.session;
    wrapped_text(printed("%s: %d clusters over %zu voxels", std::filesystem::path(cv.path).filename().string().c_str(), s.centres.k, s.nonbackground_voxels));
    if (ImGui::Checkbox("show the clusters (else the TF)", &cv.active)) req.clusters_changed = true;
    ImGui::Checkbox("the SOM over its U-matrix", &cv.over_u_matrix);
    ImGui::TextDisabled("click a neuron to show or hide its cluster");
    const float side = std::min(ImGui::GetContentRegionAvail().x, 256.0f);
    const ImVec2 at = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("som", ImVec2(side, side));
    state.som_image = {static_cast<int>(at.x), static_cast<int>(at.y), static_cast<int>(side), static_cast<int>(side)};
    picture_callback(facts.pictures, PictureSlot::som);
    if (ImGui::IsItemClicked(ImGuiMouseButton_Left)) {
        const ImVec2 m = ImGui::GetIO().MousePos;
        toggle(cv, cluster_at(cv, (m.x - at.x) / side, (m.y - at.y) / side));
        cv.active = true;
        req.clusters_changed = true;
    }
    float alpha = static_cast<float>(cv.alpha), beta = static_cast<float>(cv.beta);
    const bool a = slider(req, "alpha", &alpha, "overview-alpha", "%.3f"), b = slider(req, "beta", &beta, "overview-beta", "%.4f");
    if (a || b) set_overview(cv, alpha, beta);
    if (ImGui::Button("show all")) {
        std::fill(cv.shown.begin(), cv.shown.end(), 1);
        req.clusters_changed = true;
    }
    ImGui::SameLine();
    if (ImGui::Button("hide all")) {
        std::fill(cv.shown.begin(), cv.shown.end(), 0);
        req.clusters_changed = true;
    }
    // Algorithm 1: a cluster's weight against the shown clusters moves voxels between them;
    // the session file is written back, as `vistf structures` does.
    ImGui::InputInt("cluster", &cv.weight_cluster);
    cv.weight_cluster = std::clamp(cv.weight_cluster, 1, std::max(s.centres.k, 1));
    slider(req, "weight", &cv.weight, "cluster-weight", "%.2f", ImGuiSliderFlags_Logarithmic);
    if (facts.cluster_edit.running) {
        job_progress(facts.cluster_edit, false);
    } else if (ImGui::Button("apply weight against the shown")) {
        req.cluster_weight = Requests::ClusterWeight{cv.weight_cluster - 1, cv.weight};
    }
    input_text(state, "name", cv.structure_name);
    ImGui::SameLine();
    if (ImGui::Button("save shown") && !cv.structure_name.empty()) req.save_structure = cv.structure_name;
    // A running weight edit works on a copy of the session and writes it back when it ends:
    // renames and colours made meanwhile would be lost, so they wait for it.
    ImGui::BeginDisabled(facts.cluster_edit.running);
    if (!s.structures.empty()) structures_list(state, req);
    ImGui::EndDisabled();
    for (int i = 0; i < s.centres.k && i < static_cast<int>(cv.shown.size()); ++i) {
        ImGui::PushID(i);
        bool on = cv.shown[static_cast<std::size_t>(i)] != 0;
        if (ImGui::Checkbox("##shown", &on)) {
            cv.shown[static_cast<std::size_t>(i)] = on;
            req.clusters_changed = true;
        }
        ImGui::SameLine();
        const auto& c = cv.styles[static_cast<std::size_t>(i)].rgb;
        ImGui::ColorButton("##colour", ImVec4(c[0], c[1], c[2], 1.0f), ImGuiColorEditFlags_NoTooltip, ImVec2(14, 14));
        ImGui::SameLine();
        ImGui::Text("%2d  %8zu voxels  int %.4g  gmag %.3g", i + 1, s.clusters[static_cast<std::size_t>(i)].voxels,
                    s.clusters[static_cast<std::size_t>(i)].mean_intensity, s.clusters[static_cast<std::size_t>(i)].mean_gradient);
        ImGui::PopID();
    }
}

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
