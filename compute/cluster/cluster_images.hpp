#pragma once
// Pictures of the SOM level: the U-matrix in a hot-to-cold scale (ridges hot) with the
// clusters' boundaries drawn dark, and the map painted in its clusters' colours; the pictures
// `vistf cluster` writes number each cluster with the id `vistf structures --show` takes, and a
// legend sheet lists the ids with their colours, sizes and means.
#include <array>
#include <string>
#include <vector>

#include "compute/cluster/overview.hpp"
#include "compute/cluster/two_level.hpp"
#include "engine/render/render_inputs.hpp"

namespace vistf {

/// `u` and `labels` are m x m (row-major); each neuron becomes `scale` x `scale` pixels.
RgbaImage u_matrix_image(const std::vector<float>& u, const std::vector<int>& labels, int m, int scale);
RgbaImage som_cluster_image(const std::vector<int>& labels, const std::vector<ClusterStyle>& styles, int m, int scale);

/// Per cluster 0..k-1, the neuron (row, column) deepest inside it: the farthest, in
/// 8-connected steps, from another cluster's neuron or the map's edge (ties to the lowest
/// index); {-1, -1} for a cluster that holds no neuron.
std::vector<std::array<int, 2>> cluster_label_neurons(const std::vector<int>& labels, int m, int k);
/// Writes each cluster's id (1-based, as `--show` takes it) at its label neuron, white on a
/// dark box; nothing without a font (text.hpp).
void draw_cluster_ids(RgbaImage& image, const std::vector<int>& labels, int m, int scale, int k);

/// The legend sheet: a title, then one row per cluster with its id, a swatch of its colour,
/// its voxels, mean intensity and mean gradient magnitude, in columns of at most 40 rows.
RgbaImage cluster_legend_image(const std::vector<ClusterSummary>& clusters, const std::vector<ClusterStyle>& styles, const std::string& title);

/// What `vistf cluster` writes beside a session: the U-matrix and the SOM numbered with the
/// cluster ids, and the legend sheet.
struct SomLevelPictures {
    RgbaImage u_matrix, som, legend;
};
SomLevelPictures som_level_pictures(const ClusterResult& result, int m, const std::string& title);

}  // namespace vistf
