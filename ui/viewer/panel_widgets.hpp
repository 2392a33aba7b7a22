#pragma once
// Small Dear ImGui helpers the panel's tabs share (panels*.cpp only).
#include <algorithm>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <imgui.h>

#include "ui/viewer/layout.hpp"
#include "ui/viewer/panels.hpp"
#include "ui/viewer/setting_ranges.hpp"

namespace vistf::viewer {

// A slider over the range that setting_ranges.hpp gives `setting`: a script's "set" accepts
// the same values.
inline bool slider(const char* label, float* value, std::string_view setting, const char* format, ImGuiSliderFlags flags = 0) {
    const SettingRange& r = setting_range(setting);
    return ImGui::SliderFloat(label, value, static_cast<float>(r.min), static_cast<float>(r.max), format, flags);
}

// Text input into a std::string (the Debian package ships imgui_stdlib's header only).
inline bool input_text(const char* label, std::string& value) {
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
inline bool job_progress(const JobStatus& job, bool cancellable) {
    ImGui::ProgressBar(static_cast<float>(job.fraction), ImVec2(cancellable ? -80.0f : -1.0f, 0), job.stage.c_str());
    if (!cancellable) return false;
    ImGui::SameLine();
    return ImGui::Button("Cancel");
}

// The widest label beside a field (slider, combo, input) in any tab: the fields leave room
// for it.
inline constexpr const char* kWidestFieldLabel = "scale of visible structures";

// The panel's tabs as rows of buttons in the tabs' colours, each as wide as its label (Dear
// ImGui 1.86's tab bar keeps one row and cuts the labels to fit it). Scripts open one by name
// (ViewerState::force_open_panel).
inline void tab_rows(ViewerState& state) {
    if (state.force_open_panel) {
        state.open_tab = *state.force_open_panel;
        state.force_open_panel.reset();
    }
    const ImGuiStyle& style = ImGui::GetStyle();
    const auto& names = panel_names();
    std::vector<float> widths;
    for (const auto& n : names) widths.push_back(ImGui::CalcTextSize(n.c_str()).x + 2 * style.FramePadding.x);
    const std::vector<int> rows = flow_rows(widths, ImGui::GetContentRegionAvail().x, style.ItemSpacing.x);
    for (std::size_t i = 0; i < names.size(); ++i) {
        if (i > 0 && rows[i] == rows[i - 1]) ImGui::SameLine();
        const bool open = names[i] == state.open_tab;
        ImGui::PushStyleColor(ImGuiCol_Button, ImGui::GetStyleColorVec4(open ? ImGuiCol_TabActive : ImGuiCol_Tab));
        ImGui::PushStyleColor(ImGuiCol_ButtonHovered, ImGui::GetStyleColorVec4(ImGuiCol_TabHovered));
        ImGui::PushStyleColor(ImGuiCol_ButtonActive, ImGui::GetStyleColorVec4(ImGuiCol_TabActive));
        if (ImGui::Button(names[i].c_str(), ImVec2(widths[i], 0))) state.open_tab = names[i];
        ImGui::PopStyleColor(3);
        // A button past the panel's right edge (a label wider than a row) is cut by the panel.
        if (ImGui::GetItemRectMax().x > ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x + 0.5f)
            state.clipped.push_back("tab \"" + names[i] + "\": its label is cut");
    }
}

inline bool looks_like_volume(const std::filesystem::path& p) {
    static const char* const exts[] = {".nii", ".gz", ".hdr", ".img", ".mgz", ".mgh", ".nrrd", ".nhdr", ".mha", ".mhd", ".vti", ".slc", ".dcm", ".raw", ".PAR", ".par", ".mnc"};
    const std::string e = p.extension().string();
    const std::string name = p.filename().string();
    return name == "DICOMDIR" || name == "dicomdir" || std::any_of(std::begin(exts), std::end(exts), [&](const char* x) { return e == x; });
}

/// The tabs, one function each over the state they edit (panels.cpp, panels_tf.cpp,
/// panels_tasks.cpp), drawn by draw_panels.
void file_section(ViewerState& state, Requests& req, const PanelFacts& facts);
void view_section(ViewerState& state, Requests& req);
void tf_section(ViewerState& state, Requests& req, const PanelFacts& facts);
void slices_section(ViewerState& state, Requests& req, const PanelFacts& facts);
void auto_tf_section(ViewerState& state, Requests& req, const PanelFacts& facts);
void clusters_section(ViewerState& state, Requests& req, const PanelFacts& facts);
void rules_section(ViewerState& state, Requests& req, const PanelFacts& facts);
void attention_section(ViewerState& state, Requests& req);

}  // namespace vistf::viewer
