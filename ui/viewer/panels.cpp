#include "ui/viewer/panels.hpp"

// The panel window and its file, view and slices tabs.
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

void file_section(ViewerState& state, Requests& req, const PanelFacts& facts) {
    path_field("path", state.open_path);
    input_text(state, "series", state.open_series);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("of a DICOMDIR: N as vistf info lists them, or a Series Instance UID");
    if (ImGui::Button("Open") && !state.open_path.empty()) req.open = state.open_path;
    ImGui::SameLine();
    ImGui::TextDisabled("or drop a file on the window");
    if (ImGui::TreeNode("browse")) {
        namespace fs = std::filesystem;
        std::error_code ec;
        fs::path dir = fs::absolute(state.browse_dir, ec);
        wrapped_text(dir.string());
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
    if (slider(req, "elevation", &el, "elevation", "%.0f deg")) {
        state.camera.axis_view.reset();
        state.camera.elevation_deg = el;
    }
    float zoom = static_cast<float>(state.camera.zoom);
    if (slider(req, "zoom", &zoom, "zoom", "%.2fx", ImGuiSliderFlags_Logarithmic)) state.camera.zoom = zoom;
    req.view_changed |= ImGui::Checkbox("orthographic", &state.camera.orthographic);
    ImGui::SameLine();
    req.view_changed |= ImGui::Checkbox("shading", &state.shading);
    float step = static_cast<float>(state.step);
    if (slider(req, "step (voxels)", &step, "step", "%.2f")) state.step = step;
    req.view_changed |= ImGui::Checkbox("auto exposure", &state.auto_exposure);
    if (!state.auto_exposure) {
        float g = static_cast<float>(state.exposure);
        if (slider(req, "gain", &g, "exposure", "%.2f", ImGuiSliderFlags_Logarithmic)) state.exposure = g;
    }
    wrapped_hint("drag: left orbit, right zoom, middle/shift pan; wheel zoom");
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

void draw_panels(ViewerState& state, Requests& req, const PanelFacts& facts, int height) {
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(ImVec2(static_cast<float>(kPanelWidth), static_cast<float>(height)));
    ImGui::Begin("vistf", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse);
    // ImGui measures a frame's content when it ends: what last frame drew wider than the panel
    // (by more than the pixel its rounding adds to wrapped text that fills a line). Not in the
    // frame a scrollbar comes or goes: last frame was laid out for the other width.
    state.clipped.clear();
    const int content_width = static_cast<int>(ImGui::GetContentRegionAvail().x);
    if (const float over = ImGui::GetScrollMaxX(); over > 1.5f && content_width == state.panel_content_width)
        state.clipped.push_back("tab \"" + state.open_tab + "\": a line " + std::to_string(static_cast<int>(std::ceil(over))) + " px wider than the panel");
    state.panel_content_width = content_width;
    // The fields leave room on their right for the widest label beside one, in any tab.
    const ImGuiStyle& style = ImGui::GetStyle();
    ImGui::PushItemWidth(field_width(ImGui::GetContentRegionAvail().x, ImGui::CalcTextSize(kWidestFieldLabel).x, style.ItemInnerSpacing.x, 100));
    // Wrapped at spaces: "(opacity scale 1.00)" and "k 1.00" keep their numbers whole.
    if (state.status_is_error) wrapped_text(state.status, ImVec4(1.0f, 0.45f, 0.4f, 1.0f));
    else wrapped_text(state.status);
    // The device's name wraps (it can be long); the times have a line of their own, so the
    // wrapping does not change as they do.
    wrapped_hint(facts.device);
    ImGui::TextDisabled("frame %.1f ms, render %.0f ms", facts.frame_ms, facts.render_ms);
    ImGui::Separator();
    state.histogram_image = {};
    state.tf_canvas = {};
    state.som_image = {};
    state.comparison_image = {};
    state.rules_tab_open = false;
    tab_rows(state);
    ImGui::Separator();
    const std::string& open = state.open_tab;
    if (open == "file") file_section(state, req, facts);
    else if (open == "view") view_section(state, req);
    else if (open == "tf") tf_section(state, req, facts);
    else if (open == "slices") slices_section(state, req, facts);
    else if (open == "auto-tf") auto_tf_section(state, req, facts);
    else if (open == "clusters") clusters_section(state, req, facts);
    else if (open == "rules") rules_section(state, req, facts);
    else if (open == "attention") attention_section(state, req, facts);
    ImGui::PopItemWidth();
    const ImVec2 pos = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
    state.panel_clip = {static_cast<int>(pos.x), static_cast<int>(pos.y), static_cast<int>(size.x), static_cast<int>(size.y)};
    ImGui::End();
}

}  // namespace vistf::viewer
