#pragma once
// Small Dear ImGui helpers the panel's tabs share (panels*.cpp only).
#include <algorithm>
#include <filesystem>
#include <string>
#include <string_view>

#include <imgui.h>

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

// One tab of the panel; scripts select one by name (ViewerState::force_open_panel).
inline bool tab(const char* name, ViewerState& state) {
    const bool forced = state.force_open_panel && *state.force_open_panel == name;
    if (forced) state.force_open_panel.reset();
    return ImGui::BeginTabItem(name, nullptr, forced ? ImGuiTabItemFlags_SetSelected : 0);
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
