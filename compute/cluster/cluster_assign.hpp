#pragma once
// The second level's centres and the voxels' assignment (Wang, Chapter 4):
//   centres (eq. 4.9): c_i = sum_{j in cluster i} v_j h_j / s_i, s_i = sum h_j, over the
//     neurons j of cluster i with weights v_j and hit counts h_j; a cluster without hits takes
//     its neurons' plain mean;
//   assignment (eq. 4.10): idx_p = argmin_i |f_p - c_i| / weight_i, ties to the lowest index.
//   weight editing (Algorithm 1) touches only the voxels involved.
// GPU kernel: shaders/cluster_assign.comp; assign_reference is its C++ twin.
#include <cstdint>
#include <vector>

#include "compute/cluster/som.hpp"
#include "compute/cluster/voxel_features.hpp"
#include "engine/gpu/context.hpp"

namespace vistf {

inline constexpr int kMaxClusters = 256;

struct ClusterCentres {
    int k = 0, dims = 0;
    std::vector<float> values;   ///< k x dims
    std::vector<float> weights;  ///< k, > 0 (1 unless edited)
    const float* centre(int i) const { return values.data() + static_cast<std::size_t>(i) * dims; }
};

/// `neuron_cluster[j]` in 0..k-1 per neuron.
ClusterCentres cluster_centres(const Som& som, const std::vector<std::uint32_t>& hits, const std::vector<int>& neuron_cluster, int k);

/// Lloyd iterations over the neurons with hits: each to its nearest centre (eq. 4.10's
/// score), each centre to the hit-weighted mean of its neurons. Updates `neuron_cluster`
/// (neurons without hits follow their nearest centre too). Returns the iterations run.
int refine_centres(const Som& som, const std::vector<std::uint32_t>& hits, std::vector<int>& neuron_cluster, ClusterCentres& centres, int iterations);

/// Cluster index 0..k-1 per feature row.
std::vector<std::uint32_t> assign_reference(const FeatureTable& features, const ClusterCentres& c);
std::vector<std::uint32_t> assign_gpu(const gpu::Context& ctx, const FeatureTable& features, const ClusterCentres& c);

/// The weighted score |f - c_i|^2 / weight_i^2 that the assignment minimises.
float assignment_score(const float* f, const ClusterCentres& c, int i);

/// Algorithm 1: cluster `target`'s weight becomes `weight` (centres.weights updated). If it
/// grew, each row currently in one of `selected` moves to `target` when its weighted distance
/// to `target` is now smaller than to its own cluster; if it shrank, each row of `target`
/// goes to the nearest of {target} u selected. Returns how many rows changed cluster.
std::size_t edit_cluster_weight(const FeatureTable& features, std::vector<std::uint32_t>& labels, ClusterCentres& centres, int target,
                                float weight, const std::vector<int>& selected);

}  // namespace vistf
