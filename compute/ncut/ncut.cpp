#include "compute/ncut/ncut.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Spectra/SymEigsSolver.h>

#include "compute/ncut/ncut_discretize.hpp"
#include "engine/util/errors.hpp"

namespace vistf {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// y = A^-1 x by a sparse LDL^T factorisation, as Spectra's matrix operation.
class InverseOp {
public:
    using Scalar = double;
    explicit InverseOp(const Eigen::SparseMatrix<double>& a) : n_(a.rows()) {
        ldlt_.compute(a);
        if (ldlt_.info() != Eigen::Success) throw std::runtime_error("ncut: sparse factorisation failed");
    }
    Eigen::Index rows() const { return n_; }
    Eigen::Index cols() const { return n_; }
    void perform_op(const double* x_in, double* y_out) const {
        Eigen::Map<Eigen::VectorXd>(y_out, n_) = ldlt_.solve(Eigen::Map<const Eigen::VectorXd>(x_in, n_));
    }

private:
    Eigen::Index n_;
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt_;
};

}  // namespace

Eigen::SparseMatrix<double> ncut_affinity(const NcutInput& in, const NcutParams& p, std::vector<int>& node_of_pixel, double& sigma_i,
                                          double& sigma_x) {
    const std::size_t n_pix = static_cast<std::size_t>(in.width) * in.height;
    node_of_pixel.assign(n_pix, -1);
    int nodes = 0;
    float lo = INFINITY, hi = -INFINITY;
    for (std::size_t i = 0; i < n_pix; ++i) {
        const bool ok = std::isfinite(in.values[i]) && (in.valid.empty() || in.valid[i]);
        if (!ok) continue;
        node_of_pixel[i] = nodes++;
        lo = std::min(lo, in.values[i]);
        hi = std::max(hi, in.values[i]);
    }
    sigma_i = p.sigma_i > 0 ? p.sigma_i : (hi > lo ? 0.1 * (hi - lo) : 1.0);
    sigma_x = p.sigma_x > 0 ? p.sigma_x : p.radius;
    const int r = static_cast<int>(std::floor(p.radius));
    const double inv_si2 = 1.0 / (sigma_i * sigma_i), inv_sx2 = 1.0 / (sigma_x * sigma_x), r2 = p.radius * p.radius;
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(static_cast<std::size_t>(nodes) * static_cast<std::size_t>((2 * r + 1) * (2 * r + 1) - 1));
    for (int y = 0; y < in.height; ++y)
        for (int x = 0; x < in.width; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * in.width + x;
            const int a = node_of_pixel[i];
            if (a < 0) continue;
            for (int dy = -r; dy <= r; ++dy)
                for (int dx = -r; dx <= r; ++dx) {
                    const double d2 = dx * dx + dy * dy;
                    if (d2 == 0 || d2 > r2) continue;
                    const int xx = x + dx, yy = y + dy;
                    if (xx < 0 || yy < 0 || xx >= in.width || yy >= in.height) continue;
                    const std::size_t j = static_cast<std::size_t>(yy) * in.width + xx;
                    const int b = node_of_pixel[j];
                    if (b < 0) continue;
                    const double df = in.values[i] - in.values[j];
                    t.emplace_back(a, b, std::exp(-df * df * inv_si2) * std::exp(-d2 * inv_sx2));
                }
        }
    Eigen::SparseMatrix<double> w(nodes, nodes);
    w.setFromTriplets(t.begin(), t.end());
    return w;
}

double ncut_value(const Eigen::SparseMatrix<double>& w, const std::vector<int>& labels, int k) {
    std::vector<double> cut(static_cast<std::size_t>(k), 0.0), assoc(static_cast<std::size_t>(k), 0.0);
    for (int col = 0; col < w.outerSize(); ++col)
        for (Eigen::SparseMatrix<double>::InnerIterator it(w, col); it; ++it) {
            const int a = labels[static_cast<std::size_t>(it.row())], b = labels[static_cast<std::size_t>(it.col())];
            assoc[static_cast<std::size_t>(a)] += it.value();
            if (a != b) cut[static_cast<std::size_t>(a)] += it.value();
        }
    double v = 0;
    for (int s = 0; s < k; ++s)
        if (assoc[static_cast<std::size_t>(s)] > 0) v += cut[static_cast<std::size_t>(s)] / assoc[static_cast<std::size_t>(s)];
    return v;
}

NcutEigen leading_eigenvectors(const Eigen::SparseMatrix<double>& w, int k, std::uint32_t seed, double tol) {
    const int n = static_cast<int>(w.rows());
    NcutEigen out;
    // Degrees; isolated nodes get a tiny degree so that D^-1/2 stays finite.
    Eigen::VectorXd d = Eigen::VectorXd::Zero(n);
    for (int col = 0; col < w.outerSize(); ++col)
        for (Eigen::SparseMatrix<double>::InnerIterator it(w, col); it; ++it) d[it.row()] += it.value();
    out.inv_sqrt_degree = d.unaryExpr([](double x) { return 1.0 / std::sqrt(std::max(x, 1e-12)); });
    if (k >= n) {  // tiny graphs: dense solve
        Eigen::MatrixXd m = out.inv_sqrt_degree.asDiagonal() * Eigen::MatrixXd(w) * out.inv_sqrt_degree.asDiagonal();
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(m);
        out.values = es.eigenvalues().reverse().head(k);
        out.vectors = es.eigenvectors().rowwise().reverse().leftCols(k);
        return out;
    }
    // Shift-invert: the wanted eigenvectors are those of L = I - D^-1/2 W D^-1/2 (positive
    // semi-definite) nearest 0. Lanczos on (L + eps I)^-1, factorised once by sparse LDL^T,
    // separates that end of the spectrum sharply, where plain Lanczos on the clustered
    // eigenvalues near 1 needs many restarts.
    Eigen::SparseMatrix<double> l = -(out.inv_sqrt_degree.asDiagonal() * w * out.inv_sqrt_degree.asDiagonal());
    Eigen::SparseMatrix<double> id(n, n);
    id.setIdentity();
    constexpr double kShift = 1e-3;
    l += (1.0 + kShift) * id;
    InverseOp op(l);
    // Shift-invert converges in a few restarts even with a modest Krylov space, and the
    // orthogonalisation cost grows with its square.
    const int ncv = std::min(n, k + std::max(16, k / 2));
    Spectra::SymEigsSolver<InverseOp> eigs(op, k, ncv);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    Eigen::VectorXd start(n);
    for (int i = 0; i < n; ++i) start[i] = uni(rng);
    eigs.init(start.data());
    eigs.compute(Spectra::SortRule::LargestAlge, 1000, tol, Spectra::SortRule::LargestAlge);
    out.iterations = static_cast<int>(eigs.num_iterations());
    if (eigs.info() != Spectra::CompInfo::Successful)
        out.note = "Lanczos did not fully converge in 1000 restarts; using the current vectors";
    // mu = 1 / (lambda_L + eps)  ->  eigenvalue of D^-1/2 W D^-1/2 = 1 - lambda_L
    out.values = (1.0 - (1.0 / eigs.eigenvalues().array() - kShift));
    out.vectors = eigs.eigenvectors();
    return out;
}

NcutResult normalized_cut(const NcutInput& in, const NcutParams& p, const Progress& progress) {
    const auto t0 = Clock::now();
    if (in.width < 1 || in.height < 1 || in.values.size() != static_cast<std::size_t>(in.width) * in.height)
        throw InvalidParameter("the map", std::to_string(in.width) + "x" + std::to_string(in.height) + " with " + std::to_string(in.values.size()) + " values",
                               "a non-empty map with width x height values");
    if (!in.valid.empty() && in.valid.size() != in.values.size())
        throw InvalidParameter("the mask", std::to_string(in.valid.size()) + " pixels", std::to_string(in.values.size()) + " pixels (the map's size)");
    if (p.k < 1) throw InvalidParameter("k", p.k, "1 or more");
    if (!(p.radius > 0) || p.radius > 20) throw InvalidParameter("radius", p.radius, "(0, 20]");
    if (p.sigma_i < 0 || !std::isfinite(p.sigma_i)) throw InvalidParameter("sigma-i", p.sigma_i, "[0, inf) (0: automatic)");
    if (p.sigma_x < 0 || !std::isfinite(p.sigma_x)) throw InvalidParameter("sigma-x", p.sigma_x, "[0, inf) (0: automatic)");
    NcutResult res;
    std::vector<int> node_of_pixel;
    progress.report("ncut affinity", 0);
    const Eigen::SparseMatrix<double> w = ncut_affinity(in, p, node_of_pixel, res.sigma_i, res.sigma_x);
    const int n = static_cast<int>(w.rows());
    res.invalid_pixels = in.values.size() - static_cast<std::size_t>(n);
    if (n == 0) throw InvalidParameter("the map", "no valid pixels", "at least one valid (finite, unmasked) pixel");
    if (p.k > n) throw InvalidParameter("k", p.k, "1.." + std::to_string(n) + " (the valid pixels)");
    res.timings_s.affinity = since(t0);
    progress.report("ncut affinity", 1);
    progress.throw_if_cancelled("ncut");

    std::vector<int> node_labels(static_cast<std::size_t>(n), 0);
    if (p.k > 1) {
        if (p.method == NcutParams::Method::multiclass) {
            const auto te = Clock::now();
            progress.report("ncut eigenvectors", 0);
            const NcutEigen eig = leading_eigenvectors(w, p.k, p.seed, p.tolerance);
            res.timings_s.eigen = since(te);
            progress.report("ncut eigenvectors", 1);
            progress.throw_if_cancelled("ncut");
            progress.report("ncut discretisation", 0);
            res.eigenvalues.assign(eig.values.data(), eig.values.data() + eig.values.size());
            res.eigen_iterations = eig.iterations;
            const auto td = Clock::now();
            node_labels = discretize_multiclass(eig, p.seed);
            res.timings_s.discretize = since(td);
        } else {
            progress.report("ncut recursive cuts", 0);
            RecursiveTimings rt;
            node_labels = recursive_two_way(w, p.k, p.seed, p.tolerance, rt);
            res.timings_s.eigen = rt.eigen;
            res.timings_s.discretize = rt.discretize;
        }
    }
    // Relabel by first appearance in pixel order, so labels are stable and compact.
    std::vector<int> remap(static_cast<std::size_t>(p.k), -1);
    int next = 0;
    res.labels.assign(in.values.size(), -1);
    for (std::size_t i = 0; i < in.values.size(); ++i) {
        const int node = node_of_pixel[i];
        if (node < 0) continue;
        int& m = remap[static_cast<std::size_t>(node_labels[static_cast<std::size_t>(node)])];
        if (m < 0) m = next++;
        res.labels[i] = m;
    }
    std::vector<int> relabelled(node_labels.size());
    for (std::size_t i = 0; i < node_labels.size(); ++i) relabelled[i] = remap[static_cast<std::size_t>(node_labels[i])];
    res.segment_sizes.assign(static_cast<std::size_t>(next), 0);
    for (int l : res.labels)
        if (l >= 0) ++res.segment_sizes[static_cast<std::size_t>(l)];
    res.ncut_value = ncut_value(w, relabelled, next);
    res.timings_s.total = since(t0);
    return res;
}

}  // namespace vistf
