#pragma once
// The clusters tab's state, without a window: a clustering session (`vistf cluster`'s
// SESSION.json opened in the viewer, or a clustering run from the tab, cluster_run.hpp), which
// of its clusters are shown, the overview's alpha and beta (eq. 4.11), and the SOM picture the
// panel shows and takes clicks on.
#include <optional>
#include <string>
#include <vector>

#include "compute/cluster/session.hpp"
#include "ui/viewer/pixels.hpp"

namespace vistf::viewer {

struct ClusterView {
    std::optional<ClusterSession> session;
    std::string path;                  ///< its SESSION.json; empty: made by a run here and not saved yet
    std::vector<ClusterStyle> styles;  ///< per cluster: the overview's colour and opacity
    std::vector<char> shown;           ///< per cluster
    double alpha = OverviewParams{}.alpha, beta = OverviewParams{}.beta;  ///< the sliders' eq. 4.11
    /// The sliders moved: `styles` are eq. 4.11's at alpha and beta, not the session's own overview.
    bool sliders_overview = false;
    /// How the session's own overview was made, when a run here made it (nullopt: opened from
    /// a file, which does not say): its style, and the visibility per cluster and D_JS it
    /// measured (reset once a weight edit moves voxels).
    std::optional<OverviewParams::Style> run_style;
    std::optional<ClusterVisibilityResult> visibility;
    std::string save_path;             ///< the tab's "save session" field
    bool active = false;               ///< the 3-D view shows the clusters (else the TF)
    int weight_cluster = 1;            ///< the panel's weight edit: cluster id (1-based)
    float weight = 1;                  ///< and its weight
    std::string structure_name;        ///< the name to save the shown clusters under
    bool over_u_matrix = false;        ///< the SOM picture: the U-matrix with the segments' boundaries
    std::vector<float> u_matrix;       ///< of the session's SOM, m x m
    std::vector<char> fuse;            ///< per saved structure: ticked for "show fused"
    std::string rename_to;             ///< the panel's new name for a structure
};

/// The shown clusters (0-based), ascending.
std::vector<int> shown_clusters(const ClusterView& v);

/// Starts showing `session` (its saved overview, every cluster shown).
void begin_clusters(ClusterView& v, ClusterSession session, const std::string& path);
/// The styles the renderer gets: hidden clusters at opacity 0.
std::vector<ClusterStyle> shown_styles(const ClusterView& v);
/// Recomputes the overview's opacities and colours for new alpha and beta (eq. 4.11, whatever
/// style made the session's own).
void set_overview(ClusterView& v, double alpha, double beta);
/// Back to the session's own overview (as opened or as the run made it), every style of a
/// structure shown replaced too.
void restore_overview(ClusterView& v);
/// What the 3-D view's overview is, in words, for the tab: which style made it (or the
/// sliders' eq. 4.11), and after a run here D_JS before and after and how many clusters get
/// 1% of the visibility.
std::vector<std::string> overview_lines(const ClusterView& v);
/// Cluster `i`'s share of the overview's visibility (0..1) as the run measured it; nullopt
/// when not known (opened from a file, the sliders moved, a weight edit since).
std::optional<double> visibility_share(const ClusterView& v, int i);
/// Shows the clusters of the saved structure `name` only, in its colour and opacity; false if
/// there is none of that name.
bool show_structure(ClusterView& v, const std::string& name);
/// Shows the clusters of every named structure, each in its own colour and opacity (later
/// names over earlier ones), and hides the rest; false if a name is unknown (nothing changes).
bool show_fused(ClusterView& v, const std::vector<std::string>& names);
/// Renames a saved structure; throws UsageError when `from` is unknown or `to` is empty or taken.
void rename_structure(ClusterView& v, const std::string& from, const std::string& to);
/// A saved structure's colour and opacity; its clusters take them at once if shown. Throws
/// UsageError for an unknown name or values outside [0, 1].
void restyle_structure(ClusterView& v, const std::string& name, const std::array<float, 3>& rgb, float opacity);
/// The names of the structures ticked for fusing, in the session's order.
std::vector<std::string> fuse_selection(const ClusterView& v);
/// The cluster (0-based) of the neuron at normalised (x, y) of the SOM picture (y downwards,
/// row 0 at the top, as som_cluster_image draws it); -1 outside.
int cluster_at(const ClusterView& v, double x, double y);
void toggle(ClusterView& v, int cluster);

/// The SOM painted in its clusters' colours (or, with over_u_matrix, its U-matrix on a
/// hot-to-cold scale with the clusters' boundaries dark), hidden ones dimmed, `scale` pixels
/// per neuron; `numbered`: each cluster's id (as the list and `--show` give it) written on it,
/// as `vistf cluster`'s SESSION_som.png has them.
Pixels som_picture(const ClusterView& v, int scale, bool numbered = false);

/// Whether `path` holds a cluster session (its JSON's "format"), without reading the rest.
bool is_cluster_session(const std::string& path);

}  // namespace vistf::viewer
