#pragma once
// The clusters tab's state, without a window: a clustering session (`vistf cluster`'s
// SESSION.json) opened in the viewer, which of its clusters are shown, the overview's alpha
// and beta (eq. 4.11), and the SOM picture the panel shows and takes clicks on.
#include <optional>
#include <string>
#include <vector>

#include "compute/cluster/session.hpp"
#include "ui/viewer/pixels.hpp"

namespace vistf::viewer {

struct ClusterView {
    std::optional<ClusterSession> session;
    std::string path;
    std::vector<ClusterStyle> styles;  ///< per cluster: the overview's colour and opacity
    std::vector<char> shown;           ///< per cluster
    double alpha = 0.5, beta = 0.01;   ///< of the overview (OverviewParams)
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
/// Recomputes the overview's opacities and colours for new alpha and beta.
void set_overview(ClusterView& v, double alpha, double beta);
/// Shows the clusters of the saved structure `name` only, in its colour and opacity; false if
/// there is none of that name.
bool show_structure(ClusterView& v, const std::string& name);
/// The cluster (0-based) of the neuron at normalised (x, y) of the SOM picture (y downwards,
/// row 0 at the top, as som_cluster_image draws it); -1 outside.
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
