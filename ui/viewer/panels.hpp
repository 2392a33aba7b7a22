#pragma once
// The viewer's side panel: one Dear ImGui window with a tab per task (file, view, transfer
// function, slices, auto TF). Panel code only reads the scene and edits ViewerState; whatever
// needs the engine becomes a Request for the app. No Vulkan here.
#include <optional>
#include <string>
#include <vector>

#include "ui/viewer/jobs.hpp"
#include "ui/viewer/layout.hpp"
#include "ui/viewer/picture_layer.hpp"
#include "ui/viewer/viewer_state.hpp"

namespace vistf::viewer {

class Scene;

/// What the panels show about work in progress and its results.
struct PanelFacts {
    const Scene* scene = nullptr;
    JobStatus auto_tf, rules, cluster_edit, tf_export, attention, cluster_run;
    const ExportReport* last_export = nullptr;  ///< the last export written (the app's, for this frame)
    std::vector<double> running_js;             ///< D_JS per evaluation of the auto TF running now
    std::vector<double> last_js;                ///< D_JS per evaluation of the last finished run
    bool has_histogram_image = false;           ///< a segmented IGM histogram to show
    int histogram_width = 0, histogram_height = 0;
    /// The last comparison: each variant's target and D_JS of what it shows to the int target.
    std::vector<std::pair<std::string, double>> variants;
    int comparison_width = 0, comparison_height = 0;  ///< of its sheet (0: none)
    std::string device;                         ///< where the engine renders
    double frame_ms = 0, render_ms = 0;         ///< last frame, last 3-D render
    PictureHooks pictures;                      ///< where the panels' pictures are drawn (none: not drawn)
};

/// Draws the panel at the window's left edge, `height` pixels high.
void draw_panels(ViewerState& state, Requests& requests, const PanelFacts& facts, int height);

}  // namespace vistf::viewer
