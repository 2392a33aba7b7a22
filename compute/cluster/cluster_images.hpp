#pragma once
// Pictures of the SOM level: the U-matrix in a hot-to-cold scale (ridges hot) with the
// clusters' boundaries drawn dark, and the map painted in its clusters' colours.
#include <vector>

#include "compute/cluster/overview.hpp"
#include "engine/render/render_inputs.hpp"

namespace vistf {

/// `u` and `labels` are m x m (row-major); each neuron becomes `scale` x `scale` pixels.
RgbaImage u_matrix_image(const std::vector<float>& u, const std::vector<int>& labels, int m, int scale);
RgbaImage som_cluster_image(const std::vector<int>& labels, const std::vector<ClusterStyle>& styles, int m, int scale);

}  // namespace vistf
