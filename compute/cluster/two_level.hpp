#pragma once
// The multidimensional TF by two-level clustering (Wang, Chapter 4) as one call for every
// front end:
//   background  region growing from the border (background.hpp)
//   features    per non-background voxel, on the GPU (voxel_features.hpp), normalised
//   som         a seeded 1% sample (at least 20k voxels) trains the map (som.hpp)
//   ncut        the U-matrix is cut into k clusters of neurons (ncut.hpp)
//   assignment  centres from the neurons' weights and hits (eq. 4.9), refined by Lloyd steps
//               on the hit-weighted neurons; each voxel to its nearest centre, on the GPU
//               (cluster_assign.hpp)
// The result holds what a session keeps and what the overview and the reports show.
#include <cstdint>
#include <string>
#include <vector>

#include "compute/preprocess/background.hpp"
#include "compute/cluster/cluster_assign.hpp"
#include "compute/cluster/overview.hpp"
#include "compute/cluster/som.hpp"
#include "compute/cluster/voxel_features.hpp"
#include "compute/ncut/ncut.hpp"
#include "engine/gpu/context.hpp"
#include "engine/util/progress.hpp"
#include "engine/volume/volume.hpp"

namespace vistf {

struct ClusterParams {
    BackgroundParams background;
    FeatureParams features;
    std::string normalization = "zscore";
    double sample_fraction = 0.01;       ///< of the non-background voxels, (0, 1]
    std::size_t sample_floor = 20000;    ///< at least this many (or all of them)
    SomParams som;
    int clusters = 35;
    /// umatrix: the thesis's cut of the U-matrix over all neurons; umatrix-hits: the neurons
    /// no training sample chose are left out of the cut and join the nearest cluster.
    enum class SecondLevel { umatrix, umatrix_hits } second_level = SecondLevel::umatrix;
    /// At most this many Lloyd iterations on the neurons, weighted by their hits, move eq. 4.9's
    /// centres to the means of the neurons nearest them (0: the thesis's centres as they are).
    /// Measured on the labelled CT: ARI 0.16 -> 0.24 at equal purity (BENCHMARKS.md).
    int centre_refinement = 200;
    std::uint32_t seed = 0;              ///< the sample, the SOM (random init, online order), the cut
    OverviewParams overview;
};
void validate(const ClusterParams& params);
/// "umatrix" or "umatrix-hits"; throws OptionError naming {second-level}.
ClusterParams::SecondLevel parse_second_level(const std::string& name);
/// The name parse_second_level reads.
const char* second_level_name(ClusterParams::SecondLevel level);

struct ClusterSummary {
    std::size_t voxels = 0;
    double mean_intensity = 0, mean_gradient = 0;
};

struct ClusterResult {
    Background background;
    std::vector<std::uint32_t> voxels;   ///< non-background voxels, ascending
    FeatureNormalization normalization;
    FeatureTable features;               ///< normalised, one row per voxels[r]
    SomTraining training;
    std::vector<float> u_matrix;         ///< m x m
    std::vector<int> neuron_cluster;     ///< per neuron, 0..k-1; k = centres.k, at most ClusterParams::clusters
    NcutResult ncut;                     ///< of the U-matrix
    ClusterCentres centres;
    int refinement_iterations = 0;       ///< Lloyd iterations the centres took (ClusterParams::centre_refinement)
    std::vector<std::uint32_t> assignment;  ///< per row of `features`: 0..k-1
    std::vector<std::uint16_t> ids;      ///< per voxel: 0 background, else cluster + 1
    std::vector<ClusterSummary> clusters;
    std::vector<ClusterStyle> overview;  ///< per cluster: the automatic overview's colour and opacity
    /// The overview's visibility per cluster: eq. 4.11's shares first, and with the visibility
    /// style Newton's evaluations on to the opacities in `overview`.
    ClusterVisibilityResult overview_visibility;
    struct {
        double region_growing = 0, features = 0, som = 0, ncut = 0, assignment = 0, overview = 0, total = 0;
    } timings_s;
};

/// What the user should hear about a clustering: fewer clusters than asked for (as many
/// neurons as had hits, or the cut's components, limit them). Empty when all is as asked.
std::vector<std::string> clustering_warnings(const ClusterResult& result, const ClusterParams& params);

/// Reports "background", "features", "som" (per epoch), the ncut stages, "assignment" and
/// "cluster visibility" (the overview's);
/// cancellation is checked between them.
ClusterResult run_clustering(const gpu::Context& ctx, const Volume& volume, const ClusterParams& params,
                             const Progress& progress = Progress::none());

/// The training sample: `count` distinct rows of 0..rows-1 chosen by a seeded shuffle, ascending.
std::vector<std::size_t> sample_rows(std::size_t rows, std::size_t count, std::uint32_t seed);
/// How many rows the sample takes: fraction x rows, at least min(floor, rows).
std::size_t sample_size(std::size_t rows, double fraction, std::size_t floor);

/// Per cluster: voxel count and mean raw intensity and gradient magnitude, from `ids`.
std::vector<ClusterSummary> summarize_clusters(const gpu::Context& ctx, const Volume& volume, const std::vector<float>& values,
                                               const std::vector<std::uint32_t>& voxels, const std::vector<std::uint16_t>& ids, int k);

/// The cluster-id volume (0 background, cluster + 1) from an assignment of `voxels`.
std::vector<std::uint16_t> cluster_ids(std::size_t voxel_count, const std::vector<std::uint32_t>& voxels,
                                       const std::vector<std::uint32_t>& assignment);

}  // namespace vistf
