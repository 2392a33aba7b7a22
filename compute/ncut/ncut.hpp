#pragma once
// Normalized-cut segmentation of a 2-D scalar map (Shi & Malik 2000), host code on Eigen.
//
// Graph: valid pixels are nodes; pixels i, j at distance 0 < |X_i - X_j| <= r are joined by
//   w_ij = exp(-(F_i - F_j)^2 / sigma_I^2) * exp(-|X_i - X_j|^2 / sigma_X^2).
// Relaxation: the k leading eigenvectors of D^-1/2 W D^-1/2 (Lanczos, Spectra), i.e. of
// (D - W) y = lambda D y with y = D^-1/2 z. Discretisation: Yu & Shi's multiclass method
// (default) or recursive two-way cuts at the Ncut-minimising threshold.
// Deterministic for a given seed.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/SparseCore>

#include "engine/util/progress.hpp"

namespace vistf {

struct NcutParams {
    int k = 10;                ///< segments, >= 1
    double radius = 1.0;       ///< pixels (r = 1: 4-neighbourhood)
    double sigma_i = 0;        ///< value scale; 0: 0.1 x (max - min) of the valid values
    double sigma_x = 0;        ///< distance scale in pixels; 0: radius
    enum class Method { multiclass, recursive } method = Method::multiclass;
    std::uint32_t seed = 0;
    double tolerance = 1e-3;   ///< Lanczos convergence (segmentation, not machine precision)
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
    std::size_t invalid_pixels = 0;         ///< masked or non-finite
    struct { double affinity = 0, eigen = 0, discretize = 0, total = 0; } timings_s;
    double sigma_i = 0, sigma_x = 0;        ///< as used
};

/// Throws InvalidParameter for k < 1, k above the number of valid pixels, r <= 0 or bad sigmas.
/// Reports the stages "ncut affinity", "ncut eigenvectors" and "ncut discretisation" and
/// checks for cancellation between them.
NcutResult normalized_cut(const NcutInput& input, const NcutParams& params, const Progress& progress = Progress::none());

/// The affinity graph over valid pixels; `node_of_pixel[p]` is -1 or p's node index.
Eigen::SparseMatrix<double> ncut_affinity(const NcutInput& input, const NcutParams& params, std::vector<int>& node_of_pixel,
                                          double& sigma_i, double& sigma_x);

/// Sum over segments A of cut(A, V - A) / assoc(A, V) for node labels 0..k-1.
double ncut_value(const Eigen::SparseMatrix<double>& w, const std::vector<int>& node_labels, int k);

}  // namespace vistf
