#pragma once
// Exploring a clustering session: choose clusters to show, edit a cluster's weight
// (Algorithm 1, on the features of the voxels involved only), save the shown clusters as a
// named structure, fuse saved structures into one rendering. What `vistf structures` and the
// viewer call.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "compute/cluster/session.hpp"
#include "engine/gpu/context.hpp"
#include "engine/util/progress.hpp"
#include "engine/volume/volume.hpp"

namespace vistf {

struct WeightEdit {
    int cluster = 0;          ///< 0-based
    float weight = 1;
    std::vector<int> with;    ///< the selected clusters it competes with (0-based)
};

struct StructureRequest {
    std::vector<int> show;                    ///< clusters to show (0-based)
    std::optional<std::array<float, 3>> rgb;  ///< one colour for the shown clusters (default: their overview colours)
    std::optional<float> opacity;             ///< one opacity for them (default: their overview opacities)
    std::optional<WeightEdit> weight;
    std::vector<std::string> fuse;            ///< saved structures shown as well, each in its colour
    std::optional<std::string> save_as;       ///< save the shown clusters as this structure
    /// With a weight edit: show what it did. Without `show` and `fuse` only the edited clusters
    /// (the weighted one and `with`) are shown, in their overview styles; and the voxels that
    /// changed cluster are drawn in kMovedVoxelColour whatever is shown.
    bool highlight_edit = true;
};

/// Cluster ids as users write them (1..kMaxClusters) as a request's 0-based ones; throws
/// InvalidParameter naming `option` ("show", "with").
std::vector<int> cluster_indices(const std::vector<std::int64_t>& ids, const std::string& option);
/// "3,4,7", the command line's form of ids for cluster_indices; throws OptionError naming
/// {option} for text that is no list of integers.
std::vector<std::int64_t> parse_cluster_ids(const std::string& text, const std::string& option);
/// "R,G,B", each in [0, 1]; throws OptionError naming {color}.
std::array<float, 3> parse_structure_colour(const std::string& text);
/// "C=VALUE": a cluster id and a weight, as weight_edit takes them; throws OptionError naming {weight}.
std::pair<std::int64_t, double> parse_weight_option(const std::string& text);
/// The edit of cluster `weight->first` (an id, 1-based) to weight `weight->second` against the
/// clusters `with` (ids); nullopt without a weight. Throws InvalidParameter for ids or a weight
/// out of range or a weight without `with`, OptionError for `with` without a weight.
std::optional<WeightEdit> weight_edit(const std::optional<std::pair<std::int64_t, double>>& weight, const std::optional<std::vector<std::int64_t>>& with);

/// What a request can be refused for without its session: colour and opacity outside [0, 1]
/// (OptionError naming {color}, InvalidParameter "opacity"), a weight outside (0, 1e6], a
/// weight edit with no or itself among its `with` clusters (InvalidParameter).
void validate(const StructureRequest& request);

/// The colour and opacity (per voxel length) of the voxels a highlighted weight edit moved.
inline constexpr std::array<float, 3> kMovedVoxelColour{1, 1, 1};
inline constexpr float kMovedVoxelOpacity = 0.6f;

struct StructureOutcome {
    std::vector<ClusterStyle> styles;  ///< per cluster; opacity 0 hides it
    std::size_t moved_voxels = 0;      ///< by the weight edit
    /// Per cluster (0-based), by the weight edit: voxels it had before, voxels that left it and
    /// voxels that joined it (all zero without an edit).
    std::vector<std::size_t> voxels_before, voxels_lost, voxels_gained;
    std::vector<std::uint32_t> moved;  ///< the voxels (indices into the volume) the edit moved, ascending
    bool highlight_moved = false;      ///< draw `moved` in kMovedVoxelColour (StructureRequest::highlight_edit)
    bool session_changed = false;      ///< weights, ids or structures: the session should be saved
    std::vector<std::size_t> voxels_after;  ///< per cluster after the edit (empty without one)
    std::vector<int> edited_clusters;  ///< the weighted cluster and its `with` clusters, ascending (0-based)
    std::vector<int> shown_clusters;   ///< those with an opacity above 0, ascending (0-based)
};

/// The volume file `session` (read from `session_name`) names, to be read again; throws
/// InputError for a session made from a volume in memory, which names none.
const std::string& session_volume_path(const ClusterSession& session, const std::string& session_name);

/// Throws as validate does, InvalidParameter for cluster ids out of range or unknown structure
/// names (naming the option: "show", "weight", "with", "fuse", "save-structure"), and
/// InputError when `volume` lies on another grid than the session. With neither `show` nor
/// `fuse`, every cluster is shown in its overview style.
/// `volume` is the session's volume (read again by the caller); it is used only by a weight edit.
StructureOutcome apply_structures(const gpu::Context& ctx, const Volume& volume, ClusterSession& session, const StructureRequest& request,
                                  const Progress& progress = Progress::none());

/// The label hook that renders `outcome` over `session`'s ids: its styles, and with
/// highlight_moved the moved voxels as one more label in kMovedVoxelColour. Opacities are
/// corrected for `step` voxels.
LabelHook structure_label_hook(const ClusterSession& session, const StructureOutcome& outcome, double step);

}  // namespace vistf
