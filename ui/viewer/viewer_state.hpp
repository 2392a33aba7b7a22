#pragma once
// What the viewer's panels edit, and what they ask the app to do. Panels read and write a
// ViewerState and fill Requests; the app carries the requests out on the engine. Scripts
// (script.hpp) change the same state, so a script moves exactly the slider a person would.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "engine/render/camera.hpp"
#include "ui/viewer/attention_view.hpp"
#include "ui/viewer/cluster_run.hpp"
#include "ui/viewer/cluster_view.hpp"
#include "ui/viewer/rules_view.hpp"
#include "ui/viewer/setting_ranges.hpp"
#include "ui/viewer/tf_editor.hpp"
#include "ui/viewer/tf_export_view.hpp"

namespace vistf::viewer {

/// Names of the panel's sections, as scripts open them.
inline const std::vector<std::string>& panel_names() {
    static const std::vector<std::string> names{"file", "view", "tf", "slices", "auto-tf", "clusters", "rules", "attention"};
    return names;
}

inline const char* const kAutoTfTargets[] = {"int", "gmag", "occ-int", "occ-gmag"};

struct AutoTfSettings {
    int target = 0;              ///< index into kAutoTfTargets
    /// "Scale of visible structures": bins rarer than this fraction of the voxels get no
    /// target visibility (AutoTfParams' threshold), on a log slider.
    double threshold = 1e-5;
    /// "Tissue type": the prior-knowledge intensity (0..255 bins) and its width.
    bool use_prior = false;
    double prior_intensity = 128, prior_sigma = 20;
    int iterations = 10;
    /// After Newton, raise the TF's opacity level as far as D_JS allows (AutoTfParams'
    /// opacity_scale auto); off keeps Newton's TF, the thesis's form.
    bool raise_opacity = true;
};

struct Rect {
    int x = 0, y = 0, width = 0, height = 0;
    bool contains(double px, double py) const { return px >= x && py >= y && px < x + width && py < y + height; }
};

struct ViewerState {
    CameraSpec camera;
    bool show_slices = true;
    std::array<int, 3> slice{0, 0, 0};  ///< index across x (sagittal), y (coronal), z (axial)
    double window = 1, level = 0.5;
    bool shading = true;
    double step = 0.5;
    bool auto_exposure = true;
    double exposure = 1;
    std::string open_path, tf_path, browse_dir = ".";
    std::string open_series;  ///< of a DICOMDIR opened from the file tab: N or a Series Instance UID (--series)
    std::string tf_label;  ///< the TF in use: a preset's name, "auto TF", or its file
    std::string status;  ///< the last thing that happened, or went wrong
    bool status_is_error = false;
    AutoTfSettings auto_tf;
    TfEditor editor;  ///< the TF tab's widgets or curve
    TfExportSettings tf_export;  ///< the TF tab's Export...: format and file
    ClusterView clusters;  ///< the clusters tab's session
    ClusterRunSettings cluster_run;  ///< the clusters tab's options for clustering the open volume
    AttentionView attention;  ///< the attention tab's recordings and result
    RulesView rules;          ///< the rules tab's painting and rules
    bool rules_tab_open = false;  ///< set by the panels each frame: the slice views take the brush
    std::optional<std::string> force_open_panel;  ///< scripts open a panel by name
    std::string open_tab = "file";  ///< the panel's tab shown (one of panel_names())
    int panel_content_width = 0;  ///< what the panel's lines may fill, in pixels (set each frame)
    // Filled by the panels each frame, for the app:
    Rect panel_clip;          ///< the panel window's visible area
    Rect histogram_image;     ///< where the segmented IGM histogram goes (empty: not shown)
    Rect tf_canvas;           ///< where the TF editor's canvas goes (empty: not shown)
    Rect som_image;           ///< where the clusters tab's SOM goes (empty: not shown)
    Rect comparison_image;    ///< where the six variants' sheet goes (empty: not shown)
    /// What the panel could not show whole this frame (a tab's label cut, a line wider than
    /// the panel, a picture shrunk): the frame log lists it, so tests can see it.
    std::vector<std::string> clipped;
};

struct Requests {
    std::optional<std::string> open, load_tf, save_tf, preset;
    bool run_auto_tf = false, cancel_auto_tf = false;
    bool run_comparison = false;  ///< the six variants of Fig. 3.4
    std::optional<std::string> use_variant;  ///< show the compared variant of this target
    bool tf_edited = false;       ///< the editor changed: draw its TF
    struct ExportTf {
        TfExportFormat format{};
        std::string path;         ///< the main file; a vtk export adds PATH_apply.py beside it
    };
    std::optional<ExportTf> export_tf;  ///< the TF in use, for another tool, with its loss
    bool cancel_export = false;
    bool clusters_changed = false;  ///< shown clusters, their styles, or clusters vs TF
    struct ClusterWeight {
        int cluster = 0;  ///< 0-based
        float weight = 1;
    };
    std::optional<ClusterWeight> cluster_weight;  ///< Algorithm 1 against the shown clusters
    std::optional<std::string> save_structure;    ///< the shown clusters, under this name
    bool structures_edited = false;  ///< renamed or recoloured: write the session back
    bool run_clustering = false, cancel_clustering = false;  ///< the open volume, with ViewerState::cluster_run
    std::optional<std::string> save_session;  ///< the session shown, to this SESSION.json
    bool learn_rules = false, cancel_rules = false;
    bool rules_changed = false;   ///< k, context, or the enhancement switched on or off
    bool rules_painted = false;   ///< the painting changed: draw the slices again
    std::optional<std::string> save_rules, load_rules;  ///< a rule template (RULES.json)
    bool run_attention = false, cancel_attention = false;  ///< the attention tab's analysis
    bool view_changed = false;    ///< camera or lighting: render the 3-D view again
    bool slices_changed = false;  ///< slice index or window/level
    bool reset_window = false;
    bool reset_camera = false;

    /// What a change of a setting asks for (setting_ranges.hpp), as its slider or "set" made it.
    void changed(SettingEffect e) {
        view_changed |= e == SettingEffect::view;
        slices_changed |= e == SettingEffect::slices;
        rules_changed |= e == SettingEffect::rules;
        clusters_changed |= e == SettingEffect::clusters;
    }
};

}  // namespace vistf::viewer
