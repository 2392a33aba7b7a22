#include "compute/ncut/ncut_eigen.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <tuple>

#include <Eigen/SparseCholesky>
#include <Spectra/SymEigsSolver.h>

namespace vistf {

const char* eigen_method_name(EigenMethod m) {
    switch (m) {
        case EigenMethod::automatic: return "automatic";
        case EigenMethod::dense: return "dense";
        case EigenMethod::shift_invert: return "shift-invert";
        case EigenMethod::lanczos: return "lanczos";
    }
    return "?";
}

namespace {

// v -= known known^T v: v's part in the span of the known (orthonormal) vectors removed.
template <class Vector>
void project_out(const Eigen::MatrixXd* known, Vector&& v) {
    if (known) v -= *known * (known->transpose() * v);
}

double max_column_norm(const Eigen::MatrixXd& r) { return r.cols() ? r.colwise().norm().maxCoeff() : 0.0; }

// y = M x = D^-1/2 W D^-1/2 x, counting products; with `known` (orthonormal columns), the
// deflated P M P, P = I - known known^T, whose eigenvalue 0 on the known vectors keeps a
// solver from finding them again.
struct NormalizedOp {
    const WeightOperator& w;
    const Eigen::VectorXd& s;  // D^-1/2
    mutable Eigen::VectorXd t;
    mutable long matvecs = 0;
    const Eigen::MatrixXd* known = nullptr;
    void apply(const double* x, double* y) const {
        Eigen::Map<Eigen::VectorXd> yv(y, s.size());
        t = Eigen::Map<const Eigen::VectorXd>(x, s.size());
        project_out(known, t);
        t.array() *= s.array();
        w.multiply(t.data(), y);
        yv.array() *= s.array();
        project_out(known, yv);
        ++matvecs;
    }
    Eigen::MatrixXd apply(const Eigen::MatrixXd& x) const {
        Eigen::MatrixXd y(x.rows(), x.cols());
        for (Eigen::Index c = 0; c < x.cols(); ++c) apply(x.col(c).data(), y.col(c).data());
        return y;
    }
};

Eigen::VectorXd seeded_start(Eigen::Index n, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    Eigen::VectorXd v(n);
    for (Eigen::Index i = 0; i < n; ++i) v[i] = uni(rng);
    return v;
}

// A seeded start vector outside the span of the known vectors.
Eigen::VectorXd seeded_start(Eigen::Index n, std::uint32_t seed, const Eigen::MatrixXd* known) {
    Eigen::VectorXd v = seeded_start(n, seed);
    project_out(known, v);
    return v;
}

// Rayleigh-Ritz of M on the span of the columns of q (orthonormal): the Ritz pairs, leading
// first, and the largest residual |M v - theta v|.
void rayleigh_ritz(const NormalizedOp& m, const Eigen::MatrixXd& q, NcutEigen& out) {
    const Eigen::MatrixXd mq = m.apply(q);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(q.transpose() * mq);
    out.values = es.eigenvalues().reverse();
    const Eigen::MatrixXd s = es.eigenvectors().rowwise().reverse();
    out.vectors = q * s;
    out.max_residual = max_column_norm(mq * s - out.vectors * out.values.asDiagonal());
}

NcutEigen dense_solve(const NormalizedOp& m, int k) {
    const Eigen::Index n = m.s.size();
    NcutEigen out;
    const Eigen::MatrixXd full = m.apply(Eigen::MatrixXd::Identity(n, n));
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (full + full.transpose()));
    out.values = es.eigenvalues().reverse().head(k);
    out.vectors = es.eigenvectors().rowwise().reverse().leftCols(k);
    out.max_residual = max_column_norm(m.apply(out.vectors) - out.vectors * out.values.asDiagonal());
    out.bytes = static_cast<std::size_t>(2 * n * n) * sizeof(double);
    return out;
}

// ---- shift-invert -------------------------------------------------------------------------

using Ldlt = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>;

// The factor's size is known after the symbolic analysis, before the numeric factorisation.
class AnalysedLdlt : public Ldlt {
public:
    std::size_t factor_nonzeros() const { return static_cast<std::size_t>(m_nonZerosPerCol.sum()); }
};

constexpr double kShift = 1e-3;

// (I - M + eps I) as a sparse matrix: its k eigenvalues nearest 0 are M's leading ones.
Eigen::SparseMatrix<double> shifted_laplacian(const WeightOperator& w, const Eigen::VectorXd& s) {
    Eigen::SparseMatrix<double> l = -(s.asDiagonal() * w.sparse() * s.asDiagonal());
    Eigen::SparseMatrix<double> id(w.n, w.n);
    id.setIdentity();
    l += (1.0 + kShift) * id;
    return l;
}

// y = (L + eps I)^-1 x, deflated like NormalizedOp where vectors are known.
class InverseOp {
public:
    using Scalar = double;
    InverseOp(const AnalysedLdlt& f, const Eigen::MatrixXd* known) : f_(f), known_(known) {}
    Eigen::Index rows() const { return f_.rows(); }
    Eigen::Index cols() const { return f_.cols(); }
    void perform_op(const double* x, double* y) const {
        Eigen::VectorXd xv = Eigen::Map<const Eigen::VectorXd>(x, rows());
        project_out(known_, xv);
        Eigen::Map<Eigen::VectorXd> yv(y, rows());
        yv = f_.solve(xv);
        project_out(known_, yv);
    }

private:
    const AnalysedLdlt& f_;
    const Eigen::MatrixXd* known_;
};

NcutEigen shift_invert(const NormalizedOp& m, AnalysedLdlt& ldlt, const Eigen::SparseMatrix<double>& l, const EigenRequest& rq) {
    const Eigen::Index n = m.s.size();
    NcutEigen out;
    ldlt.factorize(l);
    if (ldlt.info() != Eigen::Success) throw std::runtime_error("ncut: sparse factorisation failed");
    InverseOp op(ldlt, m.known);
    // Shift-invert converges in a few restarts even with a modest Krylov space, and the
    // orthogonalisation cost grows with its square.
    const int ncv = static_cast<int>(std::min<Eigen::Index>(n, rq.k + std::max(16, rq.k / 2)));
    Spectra::SymEigsSolver<InverseOp> eigs(op, rq.k, ncv);
    const Eigen::VectorXd start = seeded_start(n, rq.seed, m.known);
    eigs.init(start.data());
    eigs.compute(Spectra::SortRule::LargestAlge, 1000, rq.tolerance, Spectra::SortRule::LargestAlge);
    out.iterations = static_cast<int>(eigs.num_iterations());
    if (eigs.info() != Spectra::CompInfo::Successful) out.note = "Lanczos did not fully converge in 1000 restarts; using the current vectors";
    // The vectors only: the caller's Rayleigh-Ritz on M gives the values and residuals.
    out.vectors = eigs.eigenvectors();
    out.predicted_factor_nonzeros = ldlt.factor_nonzeros();
    out.bytes = ldlt.factor_nonzeros() * (sizeof(double) + sizeof(int)) + static_cast<std::size_t>(l.nonZeros()) * 12 +
                static_cast<std::size_t>(n * (ncv + 4)) * sizeof(double);
    return out;
}

// ---- Chebyshev-filtered Lanczos -----------------------------------------------------------

// A short Lanczos run on M with full reorthogonalisation. Its Ritz values and Gauss-quadrature
// weights (squared first components of the tridiagonal's eigenvectors) estimate how many of
// M's eigenvalues lie above a value: count(x) ~ n * sum of the weights of Ritz values > x
// (a one-vector Hutchinson estimate of the spectral counting function). The lowest Ritz
// value less its residual bounds the spectrum from below.
struct Probe {
    Eigen::VectorXd ritz;     ///< descending
    Eigen::VectorXd weight;   ///< quadrature weight of each Ritz value
    double lower = -1;
    /// The largest x with an estimated `count` eigenvalues at or above it.
    double value_with_count_above(double count, Eigen::Index n) const {
        double sum = 0;
        for (Eigen::Index i = 0; i < ritz.size(); ++i) {
            sum += weight[i] * static_cast<double>(n);
            if (sum >= count) return ritz[i];
        }
        return ritz[ritz.size() - 1];
    }
};

Probe lanczos_probe(const NormalizedOp& m, int steps, std::uint32_t seed) {
    const Eigen::Index n = m.s.size();
    Eigen::MatrixXd v(n, steps + 1);
    Eigen::VectorXd alpha(steps), beta(steps);
    v.col(0) = seeded_start(n, seed, m.known).normalized();
    Eigen::VectorXd w(n);
    int j = 0;
    for (; j < steps; ++j) {
        m.apply(v.col(j).data(), w.data());
        alpha[j] = v.col(j).dot(w);
        for (int pass = 0; pass < 2; ++pass) w -= v.leftCols(j + 1) * (v.leftCols(j + 1).transpose() * w);
        beta[j] = w.norm();
        if (beta[j] < 1e-10) {  // an invariant subspace: the Ritz values are exact
            ++j;
            break;
        }
        v.col(j + 1) = w / beta[j];
    }
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es;
    Eigen::VectorXd sub = beta.head(std::max(0, j - 1));
    es.computeFromTridiagonal(alpha.head(j), sub, Eigen::ComputeEigenvectors);
    Probe p;
    p.ritz = es.eigenvalues().reverse();
    p.weight = es.eigenvectors().row(0).reverse().transpose().array().square();
    const double residual_low = std::fabs(beta[j - 1] * es.eigenvectors()(j - 1, 0));
    p.lower = std::max(-1.0, p.ritz[j - 1] - residual_low);
    return p;
}

// y = p(M) x, p the Chebyshev polynomial of degree `degree` of [a, c] mapped onto [-1, 1],
// scaled so that p(1) = 1.
class ChebyshevOp {
public:
    using Scalar = double;
    ChebyshevOp(const NormalizedOp& m, double a, double c, int degree) : m_(m), e_((c - a) / 2), centre_((c + a) / 2), degree_(degree) {
        // T_j at the image of 1, by the same recurrence.
        const double t = (1.0 - centre_) / e_;
        double t0 = 1, t1 = t;
        for (int j = 2; j <= degree_; ++j) std::tie(t0, t1) = std::make_pair(t1, 2 * t * t1 - t0);
        scale_ = 1.0 / t1;
    }
    Eigen::Index rows() const { return m_.s.size(); }
    Eigen::Index cols() const { return m_.s.size(); }
    void perform_op(const double* x_in, double* y_out) const {
        const Eigen::Index n = rows();
        const Eigen::Map<const Eigen::VectorXd> x(x_in, n);
        y0_ = x;
        m_.apply(x_in, my_.data());
        y1_ = (my_ - centre_ * x) / e_;
        for (int j = 2; j <= degree_; ++j) {
            m_.apply(y1_.data(), my_.data());
            y0_ = 2.0 / e_ * (my_ - centre_ * y1_) - y0_;
            y0_.swap(y1_);
        }
        Eigen::Map<Eigen::VectorXd>(y_out, n) = scale_ * y1_;
    }
    void resize() {
        y0_.resize(rows());
        y1_.resize(rows());
        my_.resize(rows());
    }

private:
    const NormalizedOp& m_;
    double e_, centre_, scale_ = 1;
    int degree_;
    mutable Eigen::VectorXd y0_, y1_, my_;
};

// On p(M) the residual shrinks with p's slope: ask p(M)'s Ritz pairs for a tenth of the
// tolerance so that M's hold (0.3 and 1 were no faster on engine's histogram at r = 5, 10).
constexpr double kFilteredTolerance = 0.1;
// Lanczos on p(M) for the polynomial of [a, c], then Rayleigh-Ritz on M.
void filtered_run(const NormalizedOp& m, const EigenRequest& rq, double a, double c, int degree, int ncv, NcutEigen& out) {
    const Eigen::Index n = m.s.size();
    const int k = rq.k;
    ChebyshevOp op(m, a, c, degree);
    op.resize();
    Spectra::SymEigsSolver<ChebyshevOp> eigs(op, k, ncv);
    const Eigen::VectorXd start = seeded_start(n, rq.seed + 1, m.known);
    eigs.init(start.data());
    eigs.compute(Spectra::SortRule::LargestAlge, 1000, rq.tolerance * kFilteredTolerance, Spectra::SortRule::LargestAlge);
    out.iterations += static_cast<int>(eigs.num_iterations());
    if (eigs.info() != Spectra::CompInfo::Successful) out.note = "Lanczos did not fully converge in 1000 restarts; using the current vectors";
    Eigen::MatrixXd q = eigs.eigenvectors();
    rayleigh_ritz(m, q, out);
    // Polish by filtered subspace iteration where a residual is still above the tolerance.
    for (int pass = 0; pass < 4 && out.max_residual > rq.tolerance; ++pass) {
        Eigen::MatrixXd y(n, k);
        for (int col = 0; col < k; ++col) op.perform_op(out.vectors.col(col).data(), y.col(col).data());
        Eigen::HouseholderQR<Eigen::MatrixXd> qr(y);
        q = qr.householderQ() * Eigen::MatrixXd::Identity(n, k);
        rayleigh_ritz(m, q, out);
    }
}

NcutEigen filtered_lanczos(const NormalizedOp& m, const EigenRequest& rq) {
    const Eigen::Index n = m.s.size();
    const int k = rq.k;
    NcutEigen out;
    const int probe_steps = static_cast<int>(std::min<Eigen::Index>(n - 1, k + std::max(20, k / 2)));
    const Probe probe = lanczos_probe(m, probe_steps, rq.seed);
    const double a = probe.lower - 1e-3;
    const int ncv = static_cast<int>(std::min<Eigen::Index>(n, k + std::max(12, k / 2)));
    // Degree: balance a step's products (each streams the float weights, 2 bytes per directed
    // edge, and a few vectors) with its orthogonalisation against the Krylov basis (n x ncv
    // doubles, twice). On engine's histogram this picks 3 at r = 10 and 5 at r = 5, k = 55,
    // within 10% of the best degree measured. Odd, so that p(a) = -p(c): the squashed end near
    // lambda_min never competes with the wanted end.
    const double product_bytes = 2.0 * static_cast<double>(m.w.edges) + 40.0 * static_cast<double>(n);
    const double orthogonalisation_bytes = 2.0 * 8.0 * static_cast<double>(n) * 0.75 * ncv;
    const int degree = std::clamp(static_cast<int>(std::lround(orthogonalisation_bytes / product_bytes)), 3, 15) | 1;
    // The cut: where about 1.5 k + 10 eigenvalues lie above, by the probe's estimate, so
    // below lambda_k; the polynomial squashes what lies below it and stretches the rest. If
    // the estimate was high, some Ritz value comes out below the cut: cut lower and rerun;
    // in the end Lanczos on M itself (degree 1: p is linear).
    double count = 1.5 * k + 10;
    for (int attempt = 0;; ++attempt) {
        const double c = probe.value_with_count_above(count, n);
        const bool plain = attempt == 2 || !(c > a + 1e-6);
        out.filter_degree = plain ? 1 : degree;
        filtered_run(m, rq, a, plain ? a + 1 : c, out.filter_degree, ncv, out);
        if (plain || out.values.minCoeff() >= c) break;
        count *= 2;
    }
    out.bytes = static_cast<std::size_t>(n) * static_cast<std::size_t>(std::max(probe_steps + 1, ncv + 2 * k) + 6) * sizeof(double);
    return out;
}

}  // namespace

NcutEigen leading_eigenvectors(const WeightOperator& w, const Eigen::VectorXd& d, const EigenRequest& rq) {
    const Eigen::Index n = w.n;
    // Isolated nodes get a tiny degree so that D^-1/2 stays finite.
    const Eigen::VectorXd s = d.unaryExpr([](double x) { return 1.0 / std::sqrt(std::max(x, 1e-12)); });
    NormalizedOp m{w, s, {}, 0};
    EigenMethod method = rq.method;
    std::size_t factor_nonzeros = 0;
    AnalysedLdlt ldlt;
    Eigen::SparseMatrix<double> l;
    // Dense below a few hundred nodes, or where Lanczos would need nearly all of them.
    constexpr Eigen::Index kDenseNodes = 400;
    if (2 * rq.k + 12 >= n || (method == EigenMethod::automatic && n <= kDenseNodes)) method = EigenMethod::dense;
    // Shift-invert: its price is the factor, known from the symbolic analysis. The analysis
    // (ordering + column counts) is itself cheap only on sparse stencils, so wide ones go
    // straight to Lanczos: at 12+ neighbours the factor always outgrew the products here.
    const double per_node = static_cast<double>(w.edges) / static_cast<double>(std::max<Eigen::Index>(1, n));
    if (method == EigenMethod::automatic && per_node > 12) method = EigenMethod::lanczos;
    if (method == EigenMethod::automatic || method == EigenMethod::shift_invert) {
        l = shifted_laplacian(w, s);
        ldlt.analyzePattern(l);
        factor_nonzeros = ldlt.factor_nonzeros();
        if (method == EigenMethod::automatic) {
            // Measured on 256 x 256 histograms (k = 10 and 55): shift-invert was faster up to
            // 42 factor entries per node (r = 1.5: 0.9 s against 1.7 s at k = 10), Lanczos on
            // p(M) from 88 (r = 2: 1.3 s against 1.9 s). Fill per node grows only with log n
            // on 2-D grids, so the threshold holds across map sizes.
            constexpr double kMaxFactorPerNode = 64;
            method = static_cast<double>(factor_nonzeros) <= kMaxFactorPerNode * static_cast<double>(n) ? EigenMethod::shift_invert
                                                                                                           : EigenMethod::lanczos;
        }
    }
    // Known eigenvectors: the indicators D^1/2 1_C of separated parts (eigenvalue 1).
    Eigen::MatrixXd known;
    if (method != EigenMethod::dense && !w.parts.empty()) {
        const int parts = 1 + *std::max_element(w.parts.begin(), w.parts.end());
        if (parts >= 2) {
            known = Eigen::MatrixXd::Zero(n, parts);
            for (Eigen::Index i = 0; i < n; ++i)
                if (w.parts[static_cast<std::size_t>(i)] >= 0) known(i, w.parts[static_cast<std::size_t>(i)]) = std::sqrt(d[i]);
            // Largest volume first: where there are more parts than k, those are the ones kept.
            Eigen::VectorXd volume = known.colwise().squaredNorm().transpose();
            std::vector<int> order(static_cast<std::size_t>(parts));
            std::iota(order.begin(), order.end(), 0);
            std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return volume[x] > volume[y]; });
            Eigen::MatrixXd sorted(n, std::min(parts, rq.k));
            for (Eigen::Index c = 0; c < sorted.cols(); ++c) sorted.col(c) = known.col(order[static_cast<std::size_t>(c)]).normalized();
            known = std::move(sorted);
        }
    }
    const int n_known = static_cast<int>(known.cols());
    NcutEigen out;
    if (n_known > 0 && rq.k - n_known < 1) {
        rayleigh_ritz(m, known, out);  // k parts or more: their indicators are the answer
    } else {
        NormalizedOp deflated{w, s, {}, 0, n_known > 0 ? &known : nullptr};
        EigenRequest rest = rq;
        rest.k = rq.k - n_known;
        // The known vectors' residuals (<= tol / 10) and the solver's add up in the final
        // Rayleigh-Ritz: leave room for both.
        if (n_known > 0) rest.tolerance = 0.5 * rq.tolerance;
        switch (method) {
            case EigenMethod::dense: out = dense_solve(m, rq.k); break;
            case EigenMethod::shift_invert: out = shift_invert(deflated, ldlt, l, rest); break;
            default: out = filtered_lanczos(deflated, rest); break;
        }
        m.matvecs += deflated.matvecs;
        // The final values, vectors and residuals: Rayleigh-Ritz on M itself over the known
        // vectors and the solver's (filtered Lanczos alone ends with one already).
        if (method == EigenMethod::shift_invert || n_known > 0) {
            Eigen::MatrixXd basis(n, rq.k);
            // Without known vectors `known` is 0 x 0, which Eigen's comma initializer refuses
            // (an assertion: debug and sanitizer builds abort) beside n-row blocks.
            if (n_known > 0) basis << known, out.vectors;
            else basis = out.vectors;
            Eigen::HouseholderQR<Eigen::MatrixXd> qr(basis);
            const Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(n, rq.k);
            rayleigh_ritz(m, q, out);
        }
    }
    out.separated_parts = n_known;
    out.method = method;
    out.matvecs = m.matvecs;
    out.inv_sqrt_degree = s;
    out.predicted_factor_nonzeros = factor_nonzeros;
    return out;
}

namespace {
// A sparse matrix's edges, in the form separated_parts reads a graph.
struct SparseEdges {
    const Eigen::SparseMatrix<double>& w;
    int nodes() const { return static_cast<int>(w.rows()); }
    template <class F>
    void for_each_edge(F&& f) const {
        for (int col = 0; col < w.outerSize(); ++col)
            for (Eigen::SparseMatrix<double>::InnerIterator it(w, col); it; ++it) f(static_cast<int>(it.row()), col, it.value());
    }
};
}  // namespace

NcutEigen leading_eigenvectors(const Eigen::SparseMatrix<double>& w, const EigenRequest& rq) {
    WeightOperator op;
    op.n = w.rows();
    op.edges = static_cast<std::size_t>(w.nonZeros());
    op.multiply = [&w](const double* x, double* y) {
        Eigen::Map<Eigen::VectorXd>(y, w.rows()) = w * Eigen::Map<const Eigen::VectorXd>(x, w.cols());
    };
    op.sparse = [&w] { return w; };
    const SparseEdges edges{w};
    Eigen::VectorXd d = Eigen::VectorXd::Zero(w.rows());
    edges.for_each_edge([&d](int i, int, double v) { d[i] += v; });
    op.parts = separated_parts(edges, d, rq.tolerance);
    return leading_eigenvectors(op, d, rq);
}

}  // namespace vistf

