#pragma once
// Normalized-cut segmentation of a 2-D scalar map (Shi & Malik 2000), host code on Eigen.
//
// Graph: valid pixels are nodes; pixels i, j at distance 0 < |X_i - X_j| <= r are joined by
//   w_ij = exp(-(F_i - F_j)^2 / sigma_I^2) * exp(-|X_i - X_j|^2 / sigma_X^2),
// with no self-loops (w_ii = 0). (SciPy-style stencils often take |X_i - X_j| < r and keep
// the diagonal: a different graph, so compare Ncut values on one W.) Weights are stored as
// floats in a stencil (ncut_graph.hpp).
// Relaxation: the k leading eigenvectors of D^-1/2 W D^-1/2, i.e. of (D - W) y = lambda D y
// with y = D^-1/2 z, by the solver that suits the graph (ncut_eigen.hpp). Discretisation:
// Yu & Shi's multiclass method from a few seeded starts (default), or recursive two-way cuts
// at the Ncut-minimising threshold; then a greedy refinement of the labels on the graph
// (ncut_refine.hpp), of every start where that is cheap, keeping the lowest Ncut. Parts of the graph holding under 1% of its volume
// (lone pixels, islands of a masked map) are left out of the cut and join the nearest
// segment. Deterministic for a given seed.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/SparseCore>

#include "compute/ncut/ncut_eigen.hpp"
#include "engine/util/progress.hpp"

namespace vistf {

struct NcutParams {
    int k = 10;                ///< segments, >= 1
    double radius = 1.0;       ///< pixels (r = 1: 4-neighbourhood)
    double sigma_i = 0;        ///< value scale; 0: 0.1 x (max - min) of the valid values
    double sigma_x = 0;        ///< distance scale in pixels; 0: radius
    enum class Method { multiclass, recursive } method = Method::multiclass;
    std::uint32_t seed = 0;
    double tolerance = 1e-3;   ///< eigenvector residual |Mv - lambda v| (segmentation, not machine precision)
    EigenMethod eigen_method = EigenMethod::automatic;
    int restarts = 0;          ///< seeded starts of the multiclass discretisation; 0: automatic
    bool refine = true;        ///< greedy refinement of the labels on the graph
};

/// A W x H map (row-major, row 0 first). Pixels are invalid where `valid` is 0 or the value
/// is not finite; an empty `valid` means all finite pixels are valid.
struct NcutInput {
    int width = 0, height = 0;
    std::vector<float> values;
    std::vector<std::uint8_t> valid;
};

struct NcutResult {
    std::vector<int> labels;                ///< per pixel: 0..k-1, or -1 where invalid
    std::vector<std::size_t> segment_sizes; ///< pixels per label
    double ncut_value = 0;                  ///< sum over segments of cut(A, V-A) / assoc(A, V)
    std::vector<double> eigenvalues;        ///< of D^-1/2 W D^-1/2, leading first
    int eigen_iterations = 0;
    EigenMethod eigen_method = EigenMethod::dense;  ///< as chosen
    long eigen_matvecs = 0;                 ///< products W x
    int filter_degree = 0;                  ///< of the Chebyshev filter (lanczos)
    double eigen_residual = 0;              ///< max |Mv - lambda v| of the returned vectors
    std::size_t predicted_factor_nonzeros = 0;  ///< LDL^T factor size, where analysed
    std::string eigen_note;                 ///< e.g. not fully converged
    int separated_parts = 0;                ///< disconnected parts whose indicators were known eigenvectors
    std::size_t detached_pixels = 0;        ///< in parts under 1% of the graph's volume: given the nearest segment
    std::size_t edges = 0;                  ///< non-zeros of W
    std::size_t graph_bytes = 0;            ///< W as stored
    std::size_t peak_memory_bytes = 0;      ///< graph + the largest stage's working memory
    int restarts = 0;                       ///< discretisation starts tried
    double ncut_before_refine = 0;
    std::size_t refine_moves = 0;           ///< of single nodes and of groups
    std::size_t refine_group_moves = 0;     ///< of a segment's nodes within one grid tile
    int refine_passes = 0;
    std::size_t invalid_pixels = 0;         ///< masked or non-finite
    struct { double affinity = 0, eigen = 0, discretize = 0, refine = 0, total = 0; } timings_s;
    double sigma_i = 0, sigma_x = 0;        ///< as used
};

/// Throws InvalidParameter for k < 1, k above the number of valid pixels, r <= 0 or bad sigmas.
/// Reports the stages "ncut affinity", "ncut eigenvectors" and "ncut discretisation" and
/// checks for cancellation between them.
NcutResult normalized_cut(const NcutInput& input, const NcutParams& params, const Progress& progress = Progress::none());

/// The affinity graph over valid pixels as a sparse matrix (tests, peers); `node_of_pixel[p]`
/// is -1 or p's node index.
Eigen::SparseMatrix<double> ncut_affinity(const NcutInput& input, const NcutParams& params, std::vector<int>& node_of_pixel,
                                          double& sigma_i, double& sigma_x);

/// Pixels with label -1 take the label of the nearest labelled pixel (4-neighbour steps over
/// the whole grid; ties to the first reached, in pixel order).
void fill_from_nearest(int width, int height, std::vector<int>& grid_labels);

/// Sum over segments A of cut(A, V - A) / assoc(A, V) for node labels 0..k-1.
double ncut_value(const Eigen::SparseMatrix<double>& w, const std::vector<int>& node_labels, int k);

}  // namespace vistf
