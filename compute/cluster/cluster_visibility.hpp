#pragma once
// Cluster opacities that let every cluster be seen (issue 35): the visibility method of
// auto-tf (Wang, Chapter 3) applied to the clusters of the two-level clustering. The observed
// distribution is the visibility per cluster of the overview as the renderer shows it (each
// sample takes the label of its nearest voxel: the shaders' LABEL_BINS), the target gives
// each cluster a share in proportion to its importance, and Newton's method on D_JS moves the
// cluster opacities from eq. 4.11's towards it.
//
// Importance: uniform over the clusters of at least `size_floor` of the clustered voxels
// (tiny clusters get no target and fade), or in proportion to their voxel counts ("size"),
// or given per cluster (`weights`, from --importance FILE).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "compute/autotf/optimize.hpp"
#include "compute/visibility/visibility.hpp"
#include "engine/render/device_volume.hpp"
#include "engine/util/progress.hpp"

namespace vistf {

struct ClusterVisibilityParams {
    VisibilityParams visibility;  ///< views, rays, step; bins are set from the clusters
    NewtonParams newton;
    std::string importance = "uniform";  ///< uniform, size, or "weights" (use `weights`)
    std::vector<double> weights;         ///< per cluster, >= 0, with importance "weights"
    /// Where they came from, for messages: "importance" (a parameter: UsageError) or a file's
    /// name (InputError naming it).
    std::string weights_source = "importance";
    double size_floor = 0.002;           ///< of the clustered voxels, [0, 1)
    bool smooth_labels = true;           ///< as the overview renders them (LabelHook::smooth)
};
/// Throws InvalidParameter naming the first parameter out of range.
void validate(const ClusterVisibilityParams& params);

/// Target visibility per bin (bin 0 the background, always 0; bin i + 1 cluster i), summing to
/// 1, from the clusters' voxel counts. Throws InvalidParameter when no cluster gets a share.
std::vector<double> cluster_target(const std::vector<std::size_t>& cluster_voxels, const ClusterVisibilityParams& params);

struct ClusterVisibilityResult {
    std::vector<float> opacity;       ///< per cluster, per voxel length (as ClusterStyle::opacity)
    std::vector<double> target;       ///< per cluster: its share of the target visibility
    std::vector<double> share_before; ///< per cluster: its share of the visibility, initial opacities
    std::vector<double> share_after;  ///< the same with `opacity`
    /// D_JS of `initial` as given, then per Newton evaluation (whose first has the clusters
    /// without a share already hidden): iterations + 2 values, or 1 with iterations 0.
    std::vector<double> js_divergence;
    double js_before() const { return js_divergence.empty() ? 0 : js_divergence.front(); }
    double js_after() const { return js_divergence.empty() ? 0 : js_divergence.back(); }
    /// How many clusters get at least `share` of the visibility (issue 35's measure: 1%).
    std::size_t clusters_seen(double share = 0.01) const {
        std::size_t n = 0;
        for (const double s : share_after) n += s >= share ? 1 : 0;
        return n;
    }
};

/// `ids`: per voxel of `volume`, 0 background or cluster + 1; `initial`: per cluster, the
/// opacities Newton starts from (eq. 4.11's); with newton.iterations 0 only their shares are
/// measured, and `opacity` is `initial`. Reports "cluster visibility" per evaluation;
/// cancellation is checked between evaluations.
ClusterVisibilityResult balance_cluster_visibility(const DeviceVolume& volume, const std::vector<std::uint16_t>& ids,
                                                   const std::vector<std::size_t>& cluster_voxels, const std::vector<float>& initial,
                                                   const ClusterVisibilityParams& params, const Progress& progress = Progress::none());

/// --importance as the front ends take it: uniform, size, or FILE (importance_file.hpp).
void set_importance(ClusterVisibilityParams& params, const std::string& uniform_size_or_file);

/// Each cluster's share of `vis` (bin 0, the background, left out).
std::vector<double> cluster_shares(const VisibilityBins& vis);

}  // namespace vistf
