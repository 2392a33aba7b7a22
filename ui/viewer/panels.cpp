#include "ui/viewer/panels.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <imgui.h>

#include "engine/io/payload.hpp"
#include "engine/render/camera.hpp"
#include "engine/tf/presets.hpp"
#include "ui/viewer/auto_tf_job.hpp"
#include "ui/viewer/scene.hpp"
#include "ui/viewer/setting_ranges.hpp"
#include "ui/viewer/worker_job.hpp"

namespace vistf::viewer {

namespace {

// A slider over the range that setting_ranges.hpp gives `setting`: a script's "set" accepts
// the same values.
bool slider(const char* label, float* value, std::string_view setting, const char* format, ImGuiSliderFlags flags = 0) {
    const SettingRange& r = setting_range(setting);
    return ImGui::SliderFloat(label, value, static_cast<float>(r.min), static_cast<float>(r.max), format, flags);
}

// Text input into a std::string (the Debian package ships imgui_stdlib's header only).
bool input_text(const char* label, std::string& value) {
    char buffer[1024];
    const std::size_t n = std::min(value.size(), sizeof buffer - 1);
    std::copy_n(value.data(), n, buffer);
    buffer[n] = 0;
    if (!ImGui::InputText(label, buffer, sizeof buffer)) return false;
    value = buffer;
    return true;
}

// A running job's stage and fraction, with a Cancel button when `cancellable`; true when it
// was pressed.
template <class Job>
bool job_progress(const Job& job, bool cancellable) {
    const auto [stage, fraction] = job.progress();
    ImGui::ProgressBar(static_cast<float>(fraction), ImVec2(cancellable ? -80.0f : -1.0f, 0), stage.c_str());
    if (!cancellable) return false;
    ImGui::SameLine();
    return ImGui::Button("Cancel");
}

// One tab of the panel; scripts select one by name (ViewerState::force_open_panel).
bool tab(const char* name, ViewerState& state) {
    const bool forced = state.force_open_panel && *state.force_open_panel == name;
    if (forced) state.force_open_panel.reset();
    return ImGui::BeginTabItem(name, nullptr, forced ? ImGuiTabItemFlags_SetSelected : 0);
}

bool looks_like_volume(const std::filesystem::path& p) {
    static const char* const exts[] = {".nii", ".gz", ".hdr", ".img", ".mgz", ".mgh", ".nrrd", ".nhdr", ".mha", ".mhd", ".vti", ".slc", ".dcm", ".raw"};
    const std::string e = p.extension().string();
    return std::any_of(std::begin(exts), std::end(exts), [&](const char* x) { return e == x; });
}

void file_section(ViewerState& state, Requests& req, const PanelFacts& facts) {
    input_text("path", state.open_path);
    if (ImGui::Button("Open") && !state.open_path.empty()) req.open = state.open_path;
    ImGui::SameLine();
    ImGui::TextDisabled("or drop a file on the window");
    if (ImGui::TreeNode("browse")) {
        namespace fs = std::filesystem;
        std::error_code ec;
        fs::path dir = fs::absolute(state.browse_dir, ec);
        ImGui::TextWrapped("%s", dir.string().c_str());
        if (ImGui::Selectable("..")) state.browse_dir = dir.parent_path().string();
        std::vector<fs::directory_entry> entries;
        for (fs::directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec), end; !ec && it != end; it.increment(ec))
            entries.push_back(*it);
        std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
            return a.is_directory() != b.is_directory() ? a.is_directory() : a.path().filename() < b.path().filename();
        });
        ImGui::BeginChild("entries", ImVec2(0, 160), true);
        for (const auto& e : entries) {
            const std::string name = e.path().filename().string();
            if (e.is_directory()) {
                // A DICOM series is a folder: open it, or step into it.
                if (ImGui::Selectable((name + "/").c_str())) state.browse_dir = e.path().string();
                ImGui::SameLine(ImGui::GetWindowWidth() - 60);
                ImGui::PushID(name.c_str());
                if (ImGui::SmallButton("open")) req.open = state.open_path = e.path().string();
                ImGui::PopID();
            } else if (looks_like_volume(e.path()) && ImGui::Selectable(name.c_str())) {
                req.open = state.open_path = e.path().string();
            }
        }
        ImGui::EndChild();
        ImGui::TreePop();
    }
    if (facts.scene && facts.scene->has_volume()) {
        const Volume& v = facts.scene->volume();
        ImGui::Text("%zu x %zu x %zu %s (%s)", v.dims[0], v.dims[1], v.dims[2], std::string(scalar_name(v.type)).c_str(), v.format.c_str());
        ImGui::Text("spacing %.3g x %.3g x %.3g mm", v.spacing[0], v.spacing[1], v.spacing[2]);
        const auto& r = facts.scene->render_data().range;
        ImGui::Text("values %.6g .. %.6g", r.min, r.max);
    } else {
        ImGui::TextDisabled("no volume open");
    }
}

void view_section(ViewerState& state, Requests& req) {
    for (const char* v : {"+x", "-x", "+y", "-y", "+z", "-z"}) {
        if (ImGui::Button(v)) {
            state.camera.axis_view = v;
            req.view_changed = true;
        }
        ImGui::SameLine();
    }
    if (ImGui::Button("reset")) req.reset_camera = true;
    float az = static_cast<float>(state.camera.azimuth_deg), el = static_cast<float>(state.camera.elevation_deg);
    if (ImGui::SliderFloat("azimuth", &az, -180, 180, "%.0f deg")) {
        state.camera.axis_view.reset();
        state.camera.azimuth_deg = az;
        req.view_changed = true;
    }
    if (slider("elevation", &el, "elevation", "%.0f deg")) {
        state.camera.axis_view.reset();
        state.camera.elevation_deg = el;
        req.view_changed = true;
    }
    float zoom = static_cast<float>(state.camera.zoom);
    if (slider("zoom", &zoom, "zoom", "%.2fx", ImGuiSliderFlags_Logarithmic)) {
        state.camera.zoom = zoom;
        req.view_changed = true;
    }
    req.view_changed |= ImGui::Checkbox("orthographic", &state.camera.orthographic);
    ImGui::SameLine();
    req.view_changed |= ImGui::Checkbox("shading", &state.shading);
    float step = static_cast<float>(state.step);
    if (slider("step (voxels)", &step, "step", "%.2f")) {
        state.step = step;
        req.view_changed = true;
    }
    req.view_changed |= ImGui::Checkbox("auto exposure", &state.auto_exposure);
    if (!state.auto_exposure) {
        float g = static_cast<float>(state.exposure);
        if (slider("gain", &g, "exposure", "%.2f", ImGuiSliderFlags_Logarithmic)) {
            state.exposure = g;
            req.view_changed = true;
        }
    }
    ImGui::TextDisabled("drag: left orbit, right zoom, middle/shift pan; wheel zoom");
}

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
        ImGui::TextWrapped("This TF is bins only (no widgets or curve): start a new one to edit it by hand.");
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
    ImGui::TextDisabled(ed.mode == TfEditor::Mode::widgets ? "intensity ->, gradient magnitude up; drag to move, corner to resize"
                                                           : "intensity ->, opacity up; drag points, click to add");
    const float w = ImGui::GetContentRegionAvail().x, h = 200;
    const ImVec2 at = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("canvas", ImVec2(w, h));
    state.tf_canvas = {static_cast<int>(at.x), static_cast<int>(at.y), static_cast<int>(w), static_cast<int>(h)};
    const ImGuiIO& io = ImGui::GetIO();
    auto normalised = [&](ImVec2 m) { return std::array<double, 2>{(m.x - at.x) / w, 1.0 - (m.y - at.y) / h}; };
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
        if (facts.scene && facts.scene->has_volume()) ImGui::TextDisabled("click a widget or point to edit its colour and size");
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
    input_text("TF file", state.tf_path);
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
}

void slices_section(ViewerState& state, Requests& req, const PanelFacts& facts) {
    req.slices_changed |= ImGui::Checkbox("show slices", &state.show_slices);
    if (!facts.scene || !facts.scene->has_volume()) return;
    const auto& dims = facts.scene->volume().dims;
    const char* labels[] = {"sagittal (x)", "coronal (y)", "axial (z)"};
    for (int a = 0; a < 3; ++a) req.slices_changed |= ImGui::SliderInt(labels[a], &state.slice[a], 0, static_cast<int>(dims[a]) - 1);
    const auto& r = facts.scene->render_data().range;
    const float span = static_cast<float>(std::max(r.max - r.min, 1e-9));
    float window = static_cast<float>(state.window), level = static_cast<float>(state.level);
    if (ImGui::SliderFloat("window", &window, span * 1e-3f, span, "%.4g", ImGuiSliderFlags_Logarithmic)) {
        state.window = window;
        req.slices_changed = true;
    }
    if (ImGui::SliderFloat("level", &level, static_cast<float>(r.min), static_cast<float>(r.max), "%.4g")) {
        state.level = level;
        req.slices_changed = true;
    }
    if (ImGui::Button("reset window")) req.reset_window = true;
}

void auto_tf_section(ViewerState& state, Requests& req, const PanelFacts& facts) {
    AutoTfSettings& s = state.auto_tf;
    ImGui::Combo("target", &s.target, kAutoTfTargets, IM_ARRAYSIZE(kAutoTfTargets));
    // The thesis's interface (section 3.4): two sliders in the user's terms.
    float scale = static_cast<float>(std::log10(s.threshold));
    if (ImGui::SliderFloat("scale of visible structures", &scale, static_cast<float>(std::log10(setting_range("threshold").min)),
                           static_cast<float>(std::log10(setting_range("threshold").max)), "1e%.1f"))
        s.threshold = std::pow(10.0, scale);
    ImGui::Checkbox("tissue type", &s.use_prior);
    if (s.use_prior) {
        float pi = static_cast<float>(s.prior_intensity), ps = static_cast<float>(s.prior_sigma);
        if (slider("intensity", &pi, "prior-intensity", "%.0f")) s.prior_intensity = pi;
        if (slider("width", &ps, "prior-sigma", "%.0f")) s.prior_sigma = ps;
    }
    ImGui::SliderInt("iterations", &s.iterations, static_cast<int>(setting_range("iterations").min), static_cast<int>(setting_range("iterations").max));
    ImGui::Checkbox("raise the opacity level as far as D_JS allows", &s.raise_opacity);
    const bool running = facts.job && !facts.job->finished();
    if (!running) {
        if (ImGui::Button("Run auto TF")) req.run_auto_tf = true;
        ImGui::SameLine();
        if (ImGui::Button("Compare the six targets")) req.run_comparison = true;
    } else {
        if (job_progress(*facts.job, true)) req.cancel_auto_tf = true;
    }
    const std::vector<double> js = running ? facts.job->js() : facts.last_js;
    if (!js.empty()) {
        std::vector<float> f(js.begin(), js.end());
        char overlay[64];
        std::snprintf(overlay, sizeof overlay, "D_JS %.4f -> %.4f", js.front(), js.back());
        ImGui::PlotLines("D_JS", f.data(), static_cast<int>(f.size()), 0, overlay, 0.0f, FLT_MAX, ImVec2(0, 70));
    }
    if (!facts.variants.empty()) {
        ImGui::TextUnformatted("Fig. 3.4's variants (D_JS of what each shows, to the int target):");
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
    }
    if (facts.has_histogram_image) {
        ImGui::TextUnformatted("segmented IGM histogram (gradient upwards)");
        const float w = std::min(ImGui::GetContentRegionAvail().x, static_cast<float>(facts.histogram_width));
        const float h = w * facts.histogram_height / std::max(facts.histogram_width, 1);
        const ImVec2 at = ImGui::GetCursorScreenPos();
        ImGui::Dummy(ImVec2(w, h));
        state.histogram_image = {static_cast<int>(at.x), static_cast<int>(at.y), static_cast<int>(w), static_cast<int>(h)};
    }
}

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
    input_text("new name", cv.rename_to);
    if (ImGui::Button("show the ticked fused")) {
        const auto names = fuse_selection(cv);
        if (!names.empty()) req.clusters_changed |= show_fused(cv, names);
    }
}

// A clustering session: the SOM in its clusters' colours (click a neuron to show or hide
// its cluster), the overview's alpha and beta, saved structures, and the cluster list.
void clusters_section(ViewerState& state, Requests& req, const PanelFacts& facts) {
    ClusterView& cv = state.clusters;
    if (!cv.session) {
        ImGui::TextWrapped("Open a SESSION.json written by `vistf cluster` (file tab, or drop it on the window) to explore its clusters here.");
        return;
    }
    const ClusterSession& s = *cv.session;
    ImGui::TextWrapped("%s: %d clusters over %zu voxels", std::filesystem::path(cv.path).filename().string().c_str(), s.centres.k, s.nonbackground_voxels);
    if (ImGui::Checkbox("show the clusters (else the TF)", &cv.active)) req.clusters_changed = true;
    ImGui::Checkbox("the SOM over its U-matrix", &cv.over_u_matrix);
    ImGui::TextDisabled("click a neuron to show or hide its cluster");
    const float side = std::min(ImGui::GetContentRegionAvail().x, 256.0f);
    const ImVec2 at = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("som", ImVec2(side, side));
    state.som_image = {static_cast<int>(at.x), static_cast<int>(at.y), static_cast<int>(side), static_cast<int>(side)};
    if (ImGui::IsItemClicked(ImGuiMouseButton_Left)) {
        const ImVec2 m = ImGui::GetIO().MousePos;
        toggle(cv, cluster_at(cv, (m.x - at.x) / side, (m.y - at.y) / side));
        cv.active = true;
        req.clusters_changed = true;
    }
    float alpha = static_cast<float>(cv.alpha), beta = static_cast<float>(cv.beta);
    const bool a = slider("alpha", &alpha, "overview-alpha", "%.3f"), b = slider("beta", &beta, "overview-beta", "%.4f");
    if (a || b) {
        set_overview(cv, alpha, beta);
        req.clusters_changed = true;
    }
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
    slider("weight", &cv.weight, "cluster-weight", "%.2f", ImGuiSliderFlags_Logarithmic);
    if (facts.cluster_job && !facts.cluster_job->finished()) {
        job_progress(*facts.cluster_job, false);
    } else if (ImGui::Button("apply weight against the shown")) {
        req.cluster_weight = Requests::ClusterWeight{cv.weight_cluster - 1, cv.weight};
    }
    input_text("name", cv.structure_name);
    ImGui::SameLine();
    if (ImGui::Button("save shown") && !cv.structure_name.empty()) req.save_structure = cv.structure_name;
    if (!s.structures.empty()) structures_list(state, req);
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
        ImGui::TextWrapped("Open a volume, then paint the structure you want on a slice or two: rules learned from them find it in the whole volume.");
        return;
    }
    state.rules_tab_open = true;
    static const char* const axes[] = {"x (sagittal)", "y (coronal)", "z (axial)"};
    int axis = rv.axis;
    if (ImGui::Combo("slices across", &axis, axes, 3) && axis != rv.axis) {
        set_axis(rv, axis);
        req.rules_painted = true;
    }
    ImGui::TextWrapped("Paint the target with the left button on the %s slice view below (shift: erase).", axes[rv.axis]);
    const auto& dims = facts.scene->volume().dims;
    if (ImGui::SliderInt("slice", &state.slice[rv.axis], 0, static_cast<int>(dims[static_cast<std::size_t>(rv.axis)]) - 1)) req.slices_changed = true;
    float brush = static_cast<float>(rv.brush);
    if (slider("brush (voxels)", &brush, "rules-brush", "%.1f")) rv.brush = brush;
    ImGui::Checkbox("erase", &rv.erase);
    ImGui::SameLine();
    if (ImGui::Button("clear")) {
        set_axis(rv, rv.axis);
        req.rules_painted = true;
    }
    std::string painted;
    for (const auto k : rv.slices) painted += (painted.empty() ? "" : ", ") + std::to_string(k);
    ImGui::TextWrapped("labelled slices: %s", painted.empty() ? "none yet" : painted.c_str());
    ImGui::InputInt("GA seed", &rv.seed);
    rv.seed = std::clamp(rv.seed, static_cast<int>(setting_range("rules-seed").min), static_cast<int>(setting_range("rules-seed").max));
    const bool running = facts.rules_job && !facts.rules_job->finished();
    if (!running) {
        if (ImGui::Button("Learn rules")) req.learn_rules = true;
    } else {
        if (job_progress(*facts.rules_job, true)) req.cancel_rules = true;
    }
    if (!rv.fitness_curve.empty()) {
        std::vector<float> f(rv.fitness_curve.begin(), rv.fitness_curve.end());
        char overlay[64];
        std::snprintf(overlay, sizeof overlay, "best fitness %.3f", rv.fitness_curve.back());
        ImGui::PlotLines("fitness", f.data(), static_cast<int>(f.size()), 0, overlay, FLT_MAX, FLT_MAX, ImVec2(0, 60));
    }
    if (rv.rules) {
        ImGui::Text("%zu rules (fitness %.3f)%s", rv.rules->rules.size(), rv.rules->fitness, rv.fitness_curve.empty() ? ", from a template" : "");
        if (!rv.fitness_curve.empty()) ImGui::Text("Dice on the labelled slices %.3f", rv.learning_dice);
        const RuleSpace space = rv.rules->space();
        for (std::size_t i = 0; i < rv.rules->rules.size() && i < 4; ++i) ImGui::TextDisabled("%s", rule_text(space, rv.rules->rules[i]).c_str());
        if (rv.rules->rules.size() > 4) ImGui::TextDisabled("... and %zu more", rv.rules->rules.size() - 4);
        ImGui::Text("they find %zu voxels", rv.found_voxels);
        req.rules_changed |= ImGui::Checkbox("enhance the 3-D view", &rv.active);
        float k = static_cast<float>(rv.k), context = static_cast<float>(rv.context);
        if (slider("k", &k, "rules-k", "%.2f")) {
            rv.k = k;
            req.rules_changed = rv.active = true;
        }
        if (slider("surroundings", &context, "rules-context", "%.2f")) {
            rv.context = context;
            req.rules_changed = rv.active = true;
        }
    }
    input_text("template", rv.template_path);
    if (ImGui::Button("Save rules") && !rv.template_path.empty()) req.save_rules = rv.template_path;
    ImGui::SameLine();
    if (ImGui::Button("Load and apply") && !rv.template_path.empty() && !running) req.load_rules = rv.template_path;
}

// Fixation recordings on a stimulus: the image that was shown (a screenshot of a rendering)
// or the 3-D view as it is; the fixation map over it, the AOIs, ap per AOI and Q.
void attention_section(ViewerState& state, Requests& req) {
    AttentionView& av = state.attention;
    ImGui::TextWrapped("Where people looked: eye-tracking fixations (EyeLink ASC or CSV) on a stimulus, the fixation map, "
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
    input_text("file", av.new_file);
    ImGui::SameLine();
    if (ImGui::Button("add") && !av.new_file.empty()) {
        av.fixation_files.push_back(av.new_file);
        av.new_file.clear();
    }
    input_text("image shown", av.image_path);
    ImGui::TextDisabled("empty: the 3-D view as it is now");
    input_text("AOI file", av.aoi_path);
    input_text("stimulus name", av.stimulus);
    input_text("stimulus message", av.stimulus_msg);
    ImGui::Combo("eye", &av.eye, kEyeChoices, IM_ARRAYSIZE(kEyeChoices));
    float cutoff = static_cast<float>(av.cutoff);
    if (slider("cut-off (cycles)", &cutoff, "cutoff", "%.1f", ImGuiSliderFlags_Logarithmic)) av.cutoff = cutoff;
    ImGui::Checkbox("weight by duration", &av.duration_weighting);
    if (ImGui::Button("Analyse")) req.run_attention = true;
    if (!av.result) return;
    if (ImGui::Checkbox("show over the 3-D view", &av.show)) req.attention_shown = true;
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

}  // namespace

void draw_panels(ViewerState& state, Requests& req, const PanelFacts& facts, int height) {
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(ImVec2(static_cast<float>(kPanelWidth), static_cast<float>(height)));
    ImGui::Begin("vistf", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
    ImGui::PushItemWidth(190);  // room for the labels on the right
    if (!state.status.empty()) {
        if (state.status_is_error) ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.45f, 0.4f, 1.0f));
        ImGui::TextWrapped("%s", state.status.c_str());
        if (state.status_is_error) ImGui::PopStyleColor();
    }
    ImGui::TextDisabled("%s | frame %.1f ms, render %.0f ms", facts.device.c_str(), facts.frame_ms, facts.render_ms);
    ImGui::Separator();
    state.histogram_image = {};
    state.tf_canvas = {};
    state.som_image = {};
    state.comparison_image = {};
    state.rules_tab_open = false;
    if (ImGui::BeginTabBar("sections")) {
        if (tab("file", state)) {
            file_section(state, req, facts);
            ImGui::EndTabItem();
        }
        if (tab("view", state)) {
            view_section(state, req);
            ImGui::EndTabItem();
        }
        if (tab("tf", state)) {
            tf_section(state, req, facts);
            ImGui::EndTabItem();
        }
        if (tab("slices", state)) {
            slices_section(state, req, facts);
            ImGui::EndTabItem();
        }
        if (tab("auto-tf", state)) {
            auto_tf_section(state, req, facts);
            ImGui::EndTabItem();
        }
        if (tab("clusters", state)) {
            clusters_section(state, req, facts);
            ImGui::EndTabItem();
        }
        if (tab("rules", state)) {
            rules_section(state, req, facts);
            ImGui::EndTabItem();
        }
        if (tab("attention", state)) {
            attention_section(state, req);
            ImGui::EndTabItem();
        }
        ImGui::EndTabBar();
    }
    ImGui::PopItemWidth();
    const ImVec2 pos = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
    state.panel_clip = {static_cast<int>(pos.x), static_cast<int>(pos.y), static_cast<int>(size.x), static_cast<int>(size.y)};
    ImGui::End();
}

}  // namespace vistf::viewer
