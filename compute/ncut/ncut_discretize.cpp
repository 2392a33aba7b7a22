#include "compute/ncut/ncut_discretize.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/SVD>

namespace vistf {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
}  // namespace

std::vector<int> discretize_multiclass(const NcutEigen& eig, std::uint32_t seed) {
    const Eigen::Index n = eig.vectors.rows(), k = eig.vectors.cols();
    // y = D^-1/2 z, each column scaled to norm sqrt(n) with a fixed sign (ncut.m), then rows
    // normalised to unit length (discretisation.m).
    // Row-major: the loops below walk rows (one node's k coordinates at a time).
    using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    RowMatrix x = eig.inv_sqrt_degree.asDiagonal() * eig.vectors;
    for (Eigen::Index c = 0; c < k; ++c) {
        const double norm = x.col(c).norm();
        if (norm > 0) x.col(c) *= std::sqrt(static_cast<double>(n)) / norm;
        if (x(0, c) != 0) x.col(c) *= -(x(0, c) > 0 ? 1.0 : -1.0);
    }
    for (Eigen::Index r = 0; r < n; ++r) {
        const double norm = x.row(r).norm();
        x.row(r) /= norm > 0 ? norm : 1.0;
    }
    // Initial rotation: a random row, then rows as orthogonal as possible to those taken.
    std::mt19937 rng(seed);
    Eigen::MatrixXd rot = Eigen::MatrixXd::Zero(k, k);
    rot.col(0) = x.row(std::uniform_int_distribution<Eigen::Index>(0, n - 1)(rng)).transpose();
    Eigen::VectorXd c = Eigen::VectorXd::Zero(n);
    for (Eigen::Index j = 1; j < k; ++j) {
        c += (x * rot.col(j - 1)).cwiseAbs();
        Eigen::Index i = 0;
        c.minCoeff(&i);
        rot.col(j) = x.row(i).transpose();
    }
    std::vector<int> labels(static_cast<std::size_t>(n), 0);
    double last = 0;
    for (int iter = 0; iter < 20; ++iter) {  // Shi's code stops after 20 as well
        const RowMatrix xr = x * rot;
        Eigen::MatrixXd m = Eigen::MatrixXd::Zero(k, k);  // discrete^T x, without forming discrete
        for (Eigen::Index r = 0; r < n; ++r) {
            Eigen::Index best = 0;
            xr.row(r).maxCoeff(&best);
            labels[static_cast<std::size_t>(r)] = static_cast<int>(best);
            m.row(best) += x.row(r);
        }
        Eigen::JacobiSVD<Eigen::MatrixXd> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
        const double objective = 2.0 * (static_cast<double>(n) - svd.singularValues().sum());
        if (iter > 0 && std::fabs(objective - last) < std::numeric_limits<double>::epsilon() * std::max(1.0, objective)) break;
        last = objective;
        rot = svd.matrixV() * svd.matrixU().transpose();
    }
    return labels;
}

namespace {

// Two-way Ncut of splitting nodes by `side` (true/false) within the subgraph.
double two_way_ncut(const Eigen::SparseMatrix<double>& w, const std::vector<char>& side) {
    double cut = 0, assoc_a = 0, assoc_b = 0;
    for (int col = 0; col < w.outerSize(); ++col)
        for (Eigen::SparseMatrix<double>::InnerIterator it(w, col); it; ++it) {
            const bool a = side[static_cast<std::size_t>(it.row())];
            (a ? assoc_a : assoc_b) += it.value();
            if (a != static_cast<bool>(side[static_cast<std::size_t>(it.col())])) cut += it.value();
        }
    // Each cut edge is counted once from each side; cut(A,B) is half of that sum.
    cut *= 0.5;
    if (assoc_a <= 0 || assoc_b <= 0) return std::numeric_limits<double>::infinity();
    return cut / assoc_a + cut / assoc_b;
}

}  // namespace

std::vector<int> recursive_two_way(const Eigen::SparseMatrix<double>& w, int k, std::uint32_t seed, double tolerance,
                                   RecursiveTimings& timings) {
    const int n = static_cast<int>(w.rows());
    std::vector<int> labels(static_cast<std::size_t>(n), 0);
    std::vector<char> unsplittable(static_cast<std::size_t>(k), 0);
    for (int segments = 1; segments < k; ++segments) {
        // The largest segment that can still be split.
        std::vector<int> size(static_cast<std::size_t>(segments), 0);
        for (int l : labels) ++size[static_cast<std::size_t>(l)];
        int target = -1;
        for (int s = 0; s < segments; ++s)
            if (!unsplittable[static_cast<std::size_t>(s)] && size[static_cast<std::size_t>(s)] >= 2 &&
                (target < 0 || size[static_cast<std::size_t>(s)] > size[static_cast<std::size_t>(target)]))
                target = s;
        if (target < 0) break;
        std::vector<int> members, local(static_cast<std::size_t>(n), -1);
        for (int i = 0; i < n; ++i)
            if (labels[static_cast<std::size_t>(i)] == target) {
                local[static_cast<std::size_t>(i)] = static_cast<int>(members.size());
                members.push_back(i);
            }
        const int m = static_cast<int>(members.size());
        std::vector<Eigen::Triplet<double>> t;
        for (int a = 0; a < m; ++a)
            for (Eigen::SparseMatrix<double>::InnerIterator it(w, members[static_cast<std::size_t>(a)]); it; ++it) {
                const int b = local[static_cast<std::size_t>(it.row())];
                if (b >= 0) t.emplace_back(b, a, it.value());
            }
        Eigen::SparseMatrix<double> sub(m, m);
        sub.setFromTriplets(t.begin(), t.end());
        const auto te = Clock::now();
        const NcutEigen eig = leading_eigenvectors(sub, EigenRequest{2, seed + static_cast<std::uint32_t>(segments), tolerance, EigenMethod::automatic});
        timings.eigen += since(te);
        const auto td = Clock::now();
        // y = D^-1/2 z for the second eigenvector; try thresholds evenly spaced over its range.
        const Eigen::VectorXd y = eig.inv_sqrt_degree.cwiseProduct(eig.vectors.col(1));
        const double lo = y.minCoeff(), hi = y.maxCoeff();
        double best = std::numeric_limits<double>::infinity(), best_threshold = 0;
        std::vector<char> side(static_cast<std::size_t>(m));
        constexpr int kThresholds = 64;
        for (int s = 1; s < kThresholds && hi > lo; ++s) {
            const double threshold = lo + (hi - lo) * s / kThresholds;
            for (int i = 0; i < m; ++i) side[static_cast<std::size_t>(i)] = y[i] > threshold;
            const double v = two_way_ncut(sub, side);
            if (v < best) { best = v; best_threshold = threshold; }
        }
        timings.discretize += since(td);
        if (!std::isfinite(best)) {  // cannot be split (e.g. a constant vector): leave it
            unsplittable[static_cast<std::size_t>(target)] = 1;
            --segments;
            continue;
        }
        for (int i = 0; i < m; ++i)
            if (y[i] > best_threshold) labels[static_cast<std::size_t>(members[static_cast<std::size_t>(i)])] = segments;
    }
    return labels;
}

}  // namespace vistf
