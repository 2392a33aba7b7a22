#pragma once
// Small Dear ImGui helpers the panel's tabs share (panels*.cpp only).
#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <imgui.h>

#include "ui/viewer/layout.hpp"
#include "ui/viewer/panels.hpp"
#include "ui/viewer/setting_ranges.hpp"

namespace vistf::viewer {

// A slider over the range that setting_ranges.hpp gives `setting`, asking what the table says
// a change asks: a script's "set" accepts the same values and asks the same. AlwaysClamp: a
// value typed after ctrl+click stays in the range too.
inline bool slider(Requests& req, const char* label, float* value, std::string_view setting, const char* format, ImGuiSliderFlags flags = 0) {
    const SettingRange& r = setting_range(setting);
    const bool moved = ImGui::SliderFloat(label, value, static_cast<float>(r.min), static_cast<float>(r.max), format, flags | ImGuiSliderFlags_AlwaysClamp);
    if (moved) req.changed(r.effect);
    return moved;
}
inline bool slider(Requests& req, const char* label, int* value, std::string_view setting) {
    const SettingRange& r = setting_range(setting);
    const bool moved = ImGui::SliderInt(label, value, static_cast<int>(r.min), static_cast<int>(r.max), "%d", ImGuiSliderFlags_AlwaysClamp);
    if (moved) req.changed(r.effect);
    return moved;
}

inline float text_width(std::string_view s) { return ImGui::CalcTextSize(s.data(), s.data() + s.size()).x; }

// printf into a std::string, for the wrapped texts below.
inline std::string printed(const char* format, ...) IM_FMTARGS(1);
inline std::string printed(const char* format, ...) {
    char buffer[1024];
    va_list args;
    va_start(args, format);
    std::vsnprintf(buffer, sizeof buffer, format, args);
    va_end(args);
    return buffer;
}

// Text wrapped to the panel at spaces only, a number kept with its label (wrap_words):
// ImGui::TextWrapped also breaks after a '.', which splits "1.00" over two lines.
inline void wrapped_text(std::string_view text) {
    for (const auto& line : wrap_words(text, ImGui::GetContentRegionAvail().x, text_width)) ImGui::TextUnformatted(line.data(), line.data() + line.size());
}
inline void wrapped_text(std::string_view text, const ImVec4& colour) {
    ImGui::PushStyleColor(ImGuiCol_Text, colour);
    wrapped_text(text);
    ImGui::PopStyleColor();
}
// The same in the colour of hints (ImGui::TextDisabled).
inline void wrapped_hint(std::string_view text) { wrapped_text(text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled)); }

// ImGui::InputText into a std::string (the Debian package ships imgui_stdlib's header only).
inline bool input_into(const char* label, std::string& value, ImGuiInputTextFlags flags = 0, ImGuiInputTextCallback callback = nullptr, void* user = nullptr) {
    char buffer[1024];
    const std::size_t n = std::min(value.size(), sizeof buffer - 1);
    std::copy_n(value.data(), n, buffer);
    buffer[n] = 0;
    if (!ImGui::InputText(label, buffer, sizeof buffer, flags, callback, user)) return false;
    value = buffer;
    return true;
}

// The label ImGui shows for `label` (the part before "##").
inline std::string shown_label(const char* label) {
    const std::string_view l(label);
    return std::string(l.substr(0, l.find("##")));
}

// A text field at the panel's field width. A text wider than the field is cut at its end:
// while it is not being edited that goes into the frame log's "clipped" (paths use
// path_field, which shows their end instead).
inline bool input_text(ViewerState& state, const char* label, std::string& value) {
    const float shown = ImGui::CalcItemWidth() - 2 * ImGui::GetStyle().FramePadding.x;
    const bool changed = input_into(label, value);
    if (const float over = text_width(value) - shown; over > 0.5f && !ImGui::IsItemActive())
        state.clipped.push_back("field \"" + shown_label(label) + "\" in tab \"" + state.open_tab + "\": its text is cut (" + std::to_string(static_cast<int>(std::ceil(over))) + " px)");
    return changed;
}

// A path's field, as wide as the row leaves after its label and `reserve` (the width of what
// follows it on the row). Not being edited, a path wider than the field shows its end
// ("...mplates/ch2.nii.gz": the end names the file), the whole path in a tooltip; clicked, the
// field edits the whole path with the cursor at its end, so the end stays in view.
inline bool path_field(const char* label, std::string& value, float reserve = 0) {
    const ImGuiStyle& style = ImGui::GetStyle();
    const float label_width = ImGui::CalcTextSize(label, nullptr, true).x;
    const float width = std::max(ImGui::GetContentRegionAvail().x - reserve - (label_width > 0 ? style.ItemInnerSpacing.x + label_width : 0), 60.0f);
    const float shown = width - 2 * style.FramePadding.x;
    // Whether the field was being edited last frame: ImGui knows only after drawing it.
    ImGuiStorage* storage = ImGui::GetStateStorage();
    const ImGuiID editing_key = ImGui::GetID((std::string(label) + "##editing").c_str());
    const bool show_end = !storage->GetBool(editing_key) && text_width(value) > shown;
    ImGui::SetNextItemWidth(width);
    // Its own text hidden, the end is drawn over it; the label is drawn apart, after it, so
    // that it keeps its colour.
    ImGui::PushID(label);
    if (show_end) ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0, 0, 0, 0));
    // The click that starts editing puts the cursor where the whole path's text lies under the
    // mouse, not the end's: move it to the end (the callback runs once the field is active).
    const auto cursor_to_end = +[](ImGuiInputTextCallbackData* d) {
        d->CursorPos = d->SelectionStart = d->SelectionEnd = d->BufTextLen;
        return 0;
    };
    const bool changed = show_end ? input_into("##path", value, ImGuiInputTextFlags_CallbackAlways, cursor_to_end) : input_into("##path", value);
    if (show_end) ImGui::PopStyleColor();
    ImGui::PopID();
    const bool editing = ImGui::IsItemActive();
    storage->SetBool(editing_key, editing);
    if (show_end && !editing) {
        const std::string end = path_tail(value, shown, text_width);
        const ImVec2 at = ImGui::GetItemRectMin();
        ImGui::GetWindowDrawList()->AddText(ImVec2(at.x + style.FramePadding.x, at.y + style.FramePadding.y), ImGui::GetColorU32(ImGuiCol_Text), end.c_str());
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", value.c_str());
    }
    if (label_width > 0) {
        ImGui::SameLine(0, style.ItemInnerSpacing.x);
        const std::string shown_as = shown_label(label);
        ImGui::TextUnformatted(shown_as.c_str());
    }
    return changed;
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
/// panels_tasks.cpp, panels_clusters.cpp), drawn by draw_panels.
void file_section(ViewerState& state, Requests& req, const PanelFacts& facts);
void view_section(ViewerState& state, Requests& req);
void tf_section(ViewerState& state, Requests& req, const PanelFacts& facts);
void slices_section(ViewerState& state, Requests& req, const PanelFacts& facts);
void auto_tf_section(ViewerState& state, Requests& req, const PanelFacts& facts);
void clusters_section(ViewerState& state, Requests& req, const PanelFacts& facts);
void rules_section(ViewerState& state, Requests& req, const PanelFacts& facts);
void attention_section(ViewerState& state, Requests& req, const PanelFacts& facts);

}  // namespace vistf::viewer
