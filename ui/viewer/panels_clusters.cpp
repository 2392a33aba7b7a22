// The clusters tab: clustering the open volume (`vistf cluster`'s options, run on a worker
// with progress and Cancel), and the session shown — opened from a SESSION.json or made by
// the run: its overview, the SOM (numbered, click a neuron to show or hide its cluster), the
// overview's alpha and beta, weights, saved structures, saving the session, and the clusters.
#include <algorithm>
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>

#include <imgui.h>

#include "ui/viewer/panel_widgets.hpp"
#include "ui/viewer/scene.hpp"

namespace vistf::viewer {

namespace {

// A field over the range setting_ranges.hpp gives `setting` (the script's "cluster" takes the
// same), for options read when the run starts: nothing to redraw when it moves.
bool option(const char* label, int* value, std::string_view setting, ImGuiSliderFlags flags = ImGuiSliderFlags_Logarithmic) {
    const SettingRange& r = setting_range(setting);
    return ImGui::SliderInt(label, value, static_cast<int>(r.min), static_cast<int>(r.max), "%d", flags | ImGuiSliderFlags_AlwaysClamp);
}
bool option(const char* label, double* value, std::string_view setting, const char* format, ImGuiSliderFlags flags = 0) {
    const SettingRange& r = setting_range(setting);
    float f = static_cast<float>(*value);
    if (!ImGui::SliderFloat(label, &f, static_cast<float>(r.min), static_cast<float>(r.max), format, flags | ImGuiSliderFlags_AlwaysClamp)) return false;
    *value = f;
    return true;
}

// The feature list (--features) as eight ticks, four a row.
void feature_ticks(FeatureParams& fp) {
    ImGui::TextUnformatted("features:");
    const float x0 = ImGui::GetCursorPosX();  // the rows' start, indented as the section is
    for (int i = 0; i < kVoxelFeatureCount; ++i) {
        const auto f = static_cast<VoxelFeature>(i);
        const auto at = std::find(fp.features.begin(), fp.features.end(), f);
        bool on = at != fp.features.end();
        if (i % 4) ImGui::SameLine(x0 + static_cast<float>(i % 4) * 84.0f);
        if (!ImGui::Checkbox(feature_name(f), &on)) continue;
        if (on) {
            // In the order of the list (int, gmag, ...), as `--features` names them.
            fp.features.push_back(f);
            std::sort(fp.features.begin(), fp.features.end());
        } else {
            fp.features.erase(at);
        }
    }
}

// `vistf cluster`'s options, their defaults ClusterParams', and the run on the open volume.
void run_section(ViewerState& state, Requests& req, const PanelFacts& facts) {
    ClusterRunSettings& s = state.cluster_run;
    ClusterParams& p = s.params;
    // Open when the tab appears without a session, so that the way to make one is in view;
    // folded once a session lands, so that the session is.
    if (s.fold) ImGui::SetNextItemOpen(false);
    else ImGui::SetNextItemOpen(!state.clusters.session || facts.cluster_run.running, ImGuiCond_Appearing);
    s.fold = false;
    if (!ImGui::TreeNode("cluster the open volume")) return;
    ImGui::PushID("run");
    option("clusters", &p.clusters, "clusters");
    option("SOM (M x M)", &p.som.size, "som");
    option("epochs", &p.som.epochs, "epochs");
    option("sample", &p.sample_fraction, "sample", "%.4g", ImGuiSliderFlags_Logarithmic);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("fraction of the non-background voxels that trains the map (at least 20000 of them)");
    static const char* const modes[] = {"batch", "online"};
    int mode = p.som.mode == SomParams::Mode::online ? 1 : 0;
    if (ImGui::Combo("SOM mode", &mode, modes, 2)) p.som.mode = mode ? SomParams::Mode::online : SomParams::Mode::batch;
    feature_ticks(p.features);
    ImGui::InputScalar("seed", ImGuiDataType_U32, &p.seed);
    static const char* const styles[] = {"visibility", "eq. 4.11"};
    int style = p.overview.style == OverviewParams::Style::eq411 ? 1 : 0;
    if (ImGui::Combo("overview", &style, styles, 2)) p.overview.style = style ? OverviewParams::Style::eq411 : OverviewParams::Style::visibility;
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("visibility: eq. 4.11's opacities moved by Newton on D_JS until each cluster gets its share of the visibility");
    std::string& importance = p.overview.balance.importance;
    static const char* const importances[] = {"uniform", "size", "weights file"};
    int which = importance == "size" ? 1 : importance == "weights" ? 2 : 0;
    if (ImGui::Combo("importance", &which, importances, 3)) importance = which == 1 ? "size" : which == 2 ? "weights" : "uniform";
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("each cluster's share of the visibility: uniform over those above the size floor, by size, or from a JSON file");
    if (which == 2) path_field("weights", s.importance_file);
    option("size floor", &p.overview.balance.size_floor, "size-floor", "%.4f", ImGuiSliderFlags_Logarithmic);
    option("alpha##run", &p.overview.alpha, "overview-alpha", "%.3f");
    option("beta##run", &p.overview.beta, "overview-beta", "%.4f");
    if (facts.cluster_run.running) {
        if (job_progress(facts.cluster_run, true)) req.cancel_clustering = true;
    } else {
        ImGui::BeginDisabled(!facts.scene || !facts.scene->has_volume());
        if (ImGui::Button("Cluster")) req.run_clustering = true;
        ImGui::EndDisabled();
        ImGui::SameLine();
        ImGui::TextDisabled(facts.scene && facts.scene->has_volume() ? "writes nothing until saved" : "open a volume first");
    }
    ImGui::PopID();
    ImGui::TreePop();
}

// The clusters with their sizes, means and, after a run here, their share of the overview's
// visibility; a tick shows or hides each.
void cluster_list(ViewerState& state, Requests& req) {
    ClusterView& cv = state.clusters;
    const ClusterSession& s = *cv.session;
    const bool shares = visibility_share(cv, 0).has_value();
    const ImGuiStyle& style = ImGui::GetStyle();
    ImGui::SetCursorPosX(ImGui::GetCursorPosX() + ImGui::GetFrameHeight() + 14 + 2 * style.ItemSpacing.x);
    ImGui::TextDisabled(shares ? "id    voxels intensity gradient    vis" : "id    voxels intensity gradient");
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
        const ClusterSummary& cs = s.clusters[static_cast<std::size_t>(i)];
        const std::string line = printed("%2d %9zu %9.4g %8.3g", i + 1, cs.voxels, cs.mean_intensity, cs.mean_gradient);
        if (const auto share = visibility_share(cv, i)) ImGui::Text("%s %5.1f%%", line.c_str(), 100 * *share);
        else ImGui::TextUnformatted(line.c_str());
        ImGui::PopID();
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
    input_text(state, "new name", cv.rename_to);
    if (ImGui::Button("show the ticked fused")) {
        const auto names = fuse_selection(cv);
        if (!names.empty()) req.clusters_changed |= show_fused(cv, names);
    }
}

}  // namespace

// A clustering session: the run that makes one, its overview in words, the SOM in its
// clusters' colours (click a neuron to show or hide its cluster), the overview's alpha and
// beta, weights, saved structures, saving, and the cluster list.
void clusters_section(ViewerState& state, Requests& req, const PanelFacts& facts) {
    run_section(state, req, facts);
    ClusterView& cv = state.clusters;
    if (!cv.session) {
        wrapped_text("Cluster the open volume above, or open a SESSION.json written by `vistf cluster` (file tab, or drop it on the window) to explore its clusters here.");
        return;
    }
    ImGui::Separator();
    const ClusterSession& s = *cv.session;
    const std::string name = cv.path.empty() ? std::filesystem::path(s.input).filename().string() + " (clustered here, not saved)"
                                             : std::filesystem::path(cv.path).filename().string();
    wrapped_text(printed("%s: %d clusters over %zu voxels", name.c_str(), s.centres.k, s.nonbackground_voxels));
    for (const auto& line : overview_lines(cv)) wrapped_hint(line);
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
    // eq. 4.11's alpha and beta: moving them shows eq. 4.11 at them, whatever style made the
    // session's own overview (the line above says which is shown).
    float alpha = static_cast<float>(cv.alpha), beta = static_cast<float>(cv.beta);
    const bool a = slider(req, "alpha", &alpha, "overview-alpha", "%.3f"), b = slider(req, "beta", &beta, "overview-beta", "%.4f");
    if (a || b) set_overview(cv, alpha, beta);
    if (cv.sliders_overview) {
        if (ImGui::Button("the session's own overview")) {
            restore_overview(cv);
            req.clusters_changed = true;
        }
    } else {
        wrapped_hint("alpha and beta set eq. 4.11's opacities, alpha N(int gmag) + beta");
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
    // renames, colours and saving made meanwhile would be lost, so they wait for it.
    ImGui::BeginDisabled(facts.cluster_edit.running);
    const ImGuiStyle& style = ImGui::GetStyle();
    path_field("##session", cv.save_path, style.ItemSpacing.x + text_width("save session") + 2 * style.FramePadding.x);
    ImGui::SameLine();
    if (ImGui::Button("save session") && !cv.save_path.empty()) req.save_session = cv.save_path;
    if (!s.structures.empty()) structures_list(state, req);
    ImGui::EndDisabled();
    cluster_list(state, req);
}

}  // namespace vistf::viewer
