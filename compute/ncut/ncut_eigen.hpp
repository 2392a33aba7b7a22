#pragma once
// The leading eigenvectors of M = D^-1/2 W D^-1/2 for the normalized cut, by the method that
// suits the graph:
//   dense         small graphs: all eigenpairs of the dense M
//   shift-invert  Lanczos on (I - M + eps I)^-1 through a sparse LDL^T factorisation; few
//                 iterations, but the factor fills in as the affinity radius grows
//   lanczos       matrix-free: Lanczos on a Chebyshev polynomial p(M) that squashes the
//                 unwanted spectrum [lambda_min, c] into [-1, 1] and stretches [c, 1], where
//                 the wanted eigenvalues crowd near 1. Costs only products W x.
// `automatic` predicts the cost of the last two before running either (the factor's size
// from a symbolic analysis, the products from the edges) and takes the cheaper.
#include <cmath>
#include <cstdint>
#include <functional>
#include <numeric>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/SparseCore>

namespace vistf {

enum class EigenMethod { automatic, dense, shift_invert, lanczos };
const char* eigen_method_name(EigenMethod m);

/// W as the solvers see it: its size and edges, y = W x, and (for shift-invert) W itself.
struct WeightOperator {
    Eigen::Index n = 0;
    std::size_t edges = 0;  ///< non-zeros of W
    std::function<void(const double* x, double* y)> multiply;
    std::function<Eigen::SparseMatrix<double>()> sparse;
    /// Parts of the graph that are (nearly) disconnected from the rest: a part per node, -1
    /// outside them (see separated_parts); empty if none.
    std::vector<int> parts;
};

/// The parts of a graph when negligible links (M_ij < 1e-6) are cut: a part id per node,
/// numbered in node order. Graph: nodes() and for_each_edge(f), f(i, j, w_ij) for every
/// directed edge (StencilGraph, or a sparse matrix's edges).
template <class Graph>
std::vector<int> linked_parts(const Graph& graph, const Eigen::VectorXd& degree) {
    const int n = graph.nodes();
    std::vector<int> root(static_cast<std::size_t>(n));
    std::iota(root.begin(), root.end(), 0);
    auto find = [&](int i) {
        while (root[static_cast<std::size_t>(i)] != i) i = root[static_cast<std::size_t>(i)] = root[static_cast<std::size_t>(root[static_cast<std::size_t>(i)])];
        return i;
    };
    constexpr double kNegligible = 1e-6;
    graph.for_each_edge([&](int i, int j, double w) {
        if (w >= kNegligible * std::sqrt(degree[i] * degree[j])) root[static_cast<std::size_t>(find(i))] = find(j);
    });
    std::vector<int> id_of_root(static_cast<std::size_t>(n), -1), part(static_cast<std::size_t>(n));
    int parts = 0;
    for (int i = 0; i < n; ++i) {
        int& id = id_of_root[static_cast<std::size_t>(find(i))];
        if (id < 0) id = parts++;
        part[static_cast<std::size_t>(i)] = id;
    }
    return part;
}

/// Parts of the graph joined to the rest only by negligible links, such as the islands of a
/// masked histogram. Each one's indicator D^1/2 1_C is an eigenvector of M with eigenvalue 1
/// (up to a residual bounded here, <= tolerance / 10 to be kept): Lanczos from one start
/// vector finds only one vector of a multiple eigenvalue, so the solvers take these as known
/// and solve for the rest. Parts of one node and graphs of one part give none (all -1).
template <class Graph>
std::vector<int> separated_parts(const Graph& graph, const Eigen::VectorXd& degree, double tolerance) {
    const int n = graph.nodes();
    const std::vector<int> linked = linked_parts(graph, degree);
    std::vector<int> part(static_cast<std::size_t>(n), -1), size(static_cast<std::size_t>(n), 0);
    for (int l : linked) ++size[static_cast<std::size_t>(l)];
    int parts = 0;
    std::vector<int> id_of_linked(static_cast<std::size_t>(n), -1);
    for (int i = 0; i < n; ++i) {
        const int l = linked[static_cast<std::size_t>(i)];
        if (size[static_cast<std::size_t>(l)] < 2 || degree[i] <= 0) continue;
        int& id = id_of_linked[static_cast<std::size_t>(l)];
        if (id < 0) id = parts++;
        part[static_cast<std::size_t>(i)] = id;
    }
    if (parts < 2) return std::vector<int>(static_cast<std::size_t>(n), -1);
    // |M q_C - q_C|^2 <= (sum_{i in C} cut_i^2 / d_i + sum_{i not in C} w_iC cut_i / d_i) / vol(C),
    // cut_i the weight of i's negligible links.
    std::vector<double> cut(static_cast<std::size_t>(n), 0.0), bound(static_cast<std::size_t>(parts), 0.0), volume(static_cast<std::size_t>(parts), 0.0);
    graph.for_each_edge([&](int i, int j, double w) {
        if (part[static_cast<std::size_t>(i)] != part[static_cast<std::size_t>(j)] || part[static_cast<std::size_t>(i)] < 0) cut[static_cast<std::size_t>(i)] += w;
    });
    for (int i = 0; i < n; ++i)
        if (part[static_cast<std::size_t>(i)] >= 0) {
            volume[static_cast<std::size_t>(part[static_cast<std::size_t>(i)])] += degree[i];
            bound[static_cast<std::size_t>(part[static_cast<std::size_t>(i)])] += cut[static_cast<std::size_t>(i)] * cut[static_cast<std::size_t>(i)] / degree[i];
        }
    graph.for_each_edge([&](int i, int j, double w) {
        const int pj = part[static_cast<std::size_t>(j)];
        if (pj >= 0 && part[static_cast<std::size_t>(i)] != pj && degree[i] > 0) bound[static_cast<std::size_t>(pj)] += w * cut[static_cast<std::size_t>(i)] / degree[i];
    });
    std::vector<int> kept(static_cast<std::size_t>(parts), -1);
    int n_kept = 0;
    for (int c = 0; c < parts; ++c)
        if (std::sqrt(bound[static_cast<std::size_t>(c)] / volume[static_cast<std::size_t>(c)]) <= 0.1 * tolerance) kept[static_cast<std::size_t>(c)] = n_kept++;
    if (n_kept < 2) return std::vector<int>(static_cast<std::size_t>(n), -1);
    for (int& p : part)
        if (p >= 0) p = kept[static_cast<std::size_t>(p)];
    return part;
}

struct EigenRequest {
    int k = 1;
    std::uint32_t seed = 0;
    double tolerance = 1e-3;  ///< on the residual |M v - lambda v| of each unit eigenvector
    EigenMethod method = EigenMethod::automatic;
};

/// Leading eigenvectors z of M (columns, leading first) and D^-1/2.
struct NcutEigen {
    Eigen::VectorXd values;
    Eigen::MatrixXd vectors;
    Eigen::VectorXd inv_sqrt_degree;
    EigenMethod method = EigenMethod::dense;  ///< as run
    int iterations = 0;                        ///< Lanczos restarts
    long matvecs = 0;                          ///< products W x
    int filter_degree = 0;                     ///< of p (lanczos)
    double max_residual = 0;                   ///< max over the vectors of |M v - lambda v|
    std::size_t predicted_factor_nonzeros = 0; ///< of the LDL^T factor, where analysed
    std::size_t bytes = 0;                     ///< the solver's peak working memory
    int separated_parts = 0;                   ///< parts whose indicators were taken as known
    std::string note;
};

NcutEigen leading_eigenvectors(const WeightOperator& w, const Eigen::VectorXd& degrees, const EigenRequest& request);
NcutEigen leading_eigenvectors(const Eigen::SparseMatrix<double>& w, const EigenRequest& request);

}  // namespace vistf
