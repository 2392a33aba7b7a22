#pragma once
// The two discretisations of the relaxed normalized cut.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include "compute/ncut/ncut_eigen.hpp"

namespace vistf {

/// Yu & Shi (2003): rotate the (D^-1/2-scaled, row-normalised) eigenvectors towards the
/// nearest discrete partition, alternating argmax assignment and an SVD (Procrustes) step,
/// as in Shi's published Ncut code. Returns a label 0..k-1 per node.
std::vector<int> discretize_multiclass(const NcutEigen& eig, std::uint32_t seed);

struct RecursiveTimings {
    double eigen = 0, discretize = 0;
};

/// Shi & Malik's recursive two-way cuts: split the largest segment by thresholding its
/// second generalized eigenvector where the two-way Ncut is lowest, until k segments.
std::vector<int> recursive_two_way(const Eigen::SparseMatrix<double>& w, int k, std::uint32_t seed, double tolerance,
                                   RecursiveTimings& timings);

}  // namespace vistf
