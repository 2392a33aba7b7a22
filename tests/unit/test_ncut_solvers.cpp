// The normalized cut's stencil graph, its eigensolvers and its refinement: the graph against
// its definition, each solver's residuals and agreement with a dense solver, and planted
// partitions recovered at r = 1, 5 and 10.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "compute/ncut/ncut.hpp"
#include "compute/ncut/ncut_graph.hpp"
#include "compute/ncut/ncut_refine.hpp"
#include "tests/support/rand_index.hpp"

using namespace vistf;

namespace {

// A W x H map of random smooth values with some masked pixels.
NcutInput smooth_map(int w, int h, std::uint32_t seed, bool mask) {
    NcutInput in{w, h, {}, {}};
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    const double fx = 0.1 + 0.2 * u(rng), fy = 0.1 + 0.2 * u(rng);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            in.values.push_back(static_cast<float>(std::sin(fx * x) + std::cos(fy * y) + 0.3 * u(rng)));
            if (mask) in.valid.push_back(u(rng) > 0.15);
        }
    return in;
}

// `rows x cols` rectangular blocks of distinct values (steps of 1, sigma_i 0.25: weights
// across blocks near exp(-16)) with a little noise. truth: the block of each pixel.
NcutInput planted_blocks(int w, int h, int rows, int cols, std::vector<int>& truth) {
    NcutInput in{w, h, {}, {}};
    std::mt19937 rng(5);
    std::normal_distribution<double> noise(0, 0.05);
    const int order[] = {0, 3, 1, 5, 2, 4, 7, 6, 8};  // neighbouring blocks get unlike values
    truth.clear();
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const int block = (y * rows / h) * cols + x * cols / w;
            truth.push_back(block);
            in.values.push_back(static_cast<float>(order[block] + noise(rng)));
        }
    return in;
}

}  // namespace

TEST(NcutGraph, MatchesItsDefinitionAndItsProduct) {
    for (double radius : {1.0, 2.5, 5.0}) {
        const NcutInput in = smooth_map(23, 17, 3, true);
        NcutParams p;
        p.radius = radius;
        const StencilGraph g(in, p);
        // Brute force over all pairs of valid pixels at 0 < d <= r.
        const auto& node = g.node_of_pixel();
        Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(g.nodes(), g.nodes());
        for (int a = 0; a < 23 * 17; ++a)
            for (int b = 0; b < 23 * 17; ++b) {
                const int dx = a % 23 - b % 23, dy = a / 23 - b / 23;
                const double d2 = dx * dx + dy * dy;
                if (node[a] < 0 || node[b] < 0 || d2 == 0 || d2 > radius * radius) continue;
                const double df = in.values[a] - in.values[b];
                expected(node[a], node[b]) = std::exp(-df * df / (g.sigma_i() * g.sigma_i())) * std::exp(-d2 / (g.sigma_x() * g.sigma_x()));
            }
        const Eigen::MatrixXd w = Eigen::MatrixXd(g.sparse());
        EXPECT_LT((w - expected).cwiseAbs().maxCoeff(), 1e-6) << "r = " << radius;  // float weights
        EXPECT_EQ(g.edges(), static_cast<std::size_t>(g.sparse().nonZeros()));
        std::mt19937 rng(1);
        std::uniform_real_distribution<double> u(-1, 1);
        Eigen::VectorXd x(g.nodes()), y(g.nodes());
        for (int i = 0; i < g.nodes(); ++i) x[i] = u(rng);
        g.multiply(x.data(), y.data());
        EXPECT_LT((y - w * x).norm(), 1e-9 * x.norm()) << "r = " << radius;
        EXPECT_LT((g.degrees() - w.rowwise().sum()).norm(), 1e-9);
    }
}

TEST(NcutSolvers, ResidualsBelowToleranceAndAgreeWithDense) {
    // 30 x 30 planted blocks joined by weights near exp(-16): six eigenvalues within 1e-7 of
    // 1, then a clear gap. r = 3, every method.
    std::vector<int> truth;
    const NcutInput in = planted_blocks(30, 30, 2, 3, truth);
    NcutParams p;
    p.radius = 3;
    p.sigma_i = 0.25;
    const StencilGraph g(in, p);
    const Eigen::SparseMatrix<double> w = g.sparse();
    const int k = 6;
    const NcutEigen dense = leading_eigenvectors(w, EigenRequest{k, 1, 1e-8, EigenMethod::dense});
    EXPECT_EQ(dense.method, EigenMethod::dense);
    const Eigen::VectorXd s = dense.inv_sqrt_degree;
    for (EigenMethod m : {EigenMethod::dense, EigenMethod::shift_invert, EigenMethod::lanczos}) {
        for (double tol : {1e-3, 1e-6}) {
            const NcutEigen e = leading_eigenvectors(w, EigenRequest{k, 7, tol, m});
            ASSERT_EQ(e.method, m);
            ASSERT_EQ(e.vectors.cols(), k);
            // Residuals recomputed here, not taken from the solver.
            const Eigen::MatrixXd mv = s.asDiagonal() * (w * (s.asDiagonal() * e.vectors));
            for (int c = 0; c < k; ++c) {
                EXPECT_NEAR(e.vectors.col(c).norm(), 1.0, 1e-8);
                EXPECT_LE((mv.col(c) - e.values[c] * e.vectors.col(c)).norm(), tol) << eigen_method_name(m) << " vector " << c;
                EXPECT_NEAR(e.values[c], dense.values[c], 10 * tol) << eigen_method_name(m) << " value " << c;
            }
            EXPECT_LE(e.max_residual, tol);
            // The same invariant subspace: all principal angles near 0.
            const Eigen::JacobiSVD<Eigen::MatrixXd> svd(dense.vectors.transpose() * e.vectors);
            EXPECT_GT(svd.singularValues().minCoeff(), 1 - 1e-2) << eigen_method_name(m);
        }
    }
    // The same through the stencil's own product (the path normalized_cut takes).
    WeightOperator op{g.nodes(), g.edges(), [&g](const double* x, double* y) { g.multiply(x, y); }, [&g] { return g.sparse(); }, {}};
    op.parts = separated_parts(g, g.degrees(), 1e-4);
    // The six blocks hang together by weights near exp(-16): parts whose indicators are
    // eigenvectors with eigenvalue 1 to within the tolerance, which Lanczos from one start
    // vector would not find all of.
    EXPECT_GE(*std::max_element(op.parts.begin(), op.parts.end()), 1);
    const NcutEigen lz = leading_eigenvectors(op, g.degrees(), EigenRequest{k, 3, 1e-4, EigenMethod::lanczos});
    EXPECT_EQ(lz.separated_parts, 1 + *std::max_element(op.parts.begin(), op.parts.end()));
    EXPECT_LE(lz.max_residual, 1e-4);
    EXPECT_GT(lz.matvecs, 0);
    EXPECT_GE(lz.filter_degree, 1);
    for (int c = 0; c < k; ++c) EXPECT_NEAR(lz.values[c], dense.values[c], 1e-3);
}

TEST(NcutSolvers, SmoothSpectrumWithoutGapStillGivesTheLeadingValues) {
    // No planted structure: the top of the spectrum is a smooth continuum, the hard case for
    // the filter's cut.
    const NcutInput in = smooth_map(40, 36, 9, false);
    NcutParams p;
    p.radius = 4;
    const StencilGraph g(in, p);
    const Eigen::SparseMatrix<double> w = g.sparse();
    const NcutEigen dense = leading_eigenvectors(w, EigenRequest{12, 1, 1e-8, EigenMethod::dense});
    const NcutEigen lz = leading_eigenvectors(w, EigenRequest{12, 2, 1e-6, EigenMethod::lanczos});
    for (int c = 0; c < 12; ++c) EXPECT_NEAR(lz.values[c], dense.values[c], 1e-5) << c;
    EXPECT_LE(lz.max_residual, 1e-6);
}

TEST(NcutSolvers, PlantedPartitionRecoveredExactlyAtEveryRadius) {
    std::vector<int> truth;
    const NcutInput in = planted_blocks(48, 40, 2, 3, truth);
    for (double radius : {1.0, 5.0, 10.0}) {
        NcutParams p;
        p.k = 6;
        p.radius = radius;
        p.sigma_i = 0.25;
        const NcutResult r = normalized_cut(in, p);
        EXPECT_EQ(r.segment_sizes.size(), 6u);
        EXPECT_DOUBLE_EQ(test::adjusted_rand_index(truth, r.labels), 1.0) << "r = " << radius;
        EXPECT_EQ(r.eigen_method, radius < 2 ? EigenMethod::shift_invert : EigenMethod::lanczos) << "r = " << radius;
        EXPECT_LE(r.eigen_residual, p.tolerance);
        EXPECT_GT(r.peak_memory_bytes, r.graph_bytes);
    }
}

TEST(NcutRefine, LowersNcutAndRestoresAPerturbedPartition) {
    std::vector<int> truth;
    const NcutInput in = planted_blocks(36, 30, 2, 2, truth);
    NcutParams p;
    p.radius = 2;
    p.sigma_i = 0.25;
    const StencilGraph g(in, p);
    const double best = ncut_value(g, truth, 4);
    EXPECT_NEAR(best, ncut_value(g.sparse(), truth, 4), 1e-9);  // both Ncut implementations
    // Scatter pixels near the vertical block boundary (x = 18) to the other side. (A solid band
    // would be a local minimum for single moves: its pixels link to each other as strongly
    // as to their block.)
    std::vector<int> labels = truth;
    for (int y = 0; y < 30; ++y)
        for (int x = 14; x < 22; ++x)
            if ((x + 2 * y) % 3 == 0) labels[static_cast<std::size_t>(y * 36 + x)] = truth[static_cast<std::size_t>(y * 36 + (x < 18 ? 18 : 17))];
    const double before = ncut_value(g, labels, 4);
    ASSERT_GT(before, best + 0.05);
    const RefineStats st = refine_ncut(g, labels, 4);
    EXPECT_GT(st.moves, 0u);
    EXPECT_NEAR(ncut_value(g, labels, 4), best, 1e-9);
    EXPECT_EQ(labels, truth);
    // A partition that is already a local minimum stays as it is.
    std::vector<int> again = truth;
    EXPECT_EQ(refine_ncut(g, again, 4).moves, 0u);
}

TEST(NcutRefine, GroupMovesLowerNcutWhereSingleMovesStop) {
    // Noisy smooth maps started from a poor partition (8 vertical strips): single moves stop
    // in a local minimum, moving a segment's nodes within a tile at once goes much further
    // (Ncut 0.88-1.06 against 0.52-0.75 here). The running sums stay exact.
    for (std::uint32_t seed = 1; seed <= 6; ++seed) {
        const NcutInput in = smooth_map(64, 48, seed, false);
        NcutParams p;
        p.radius = 3;
        const StencilGraph g(in, p);
        std::vector<int> start(static_cast<std::size_t>(g.nodes()));
        for (int i = 0; i < g.nodes(); ++i) start[static_cast<std::size_t>(i)] = (g.pixel_of_node()[static_cast<std::size_t>(i)] % 64) / 8;
        std::vector<int> single = start, grouped = start;
        const RefineStats a = refine_ncut(g, single, 8, false);
        const RefineStats b = refine_ncut(g, grouped, 8, true);
        EXPECT_EQ(a.group_moves, 0u);
        EXPECT_NEAR(a.ncut_after, ncut_value(g, single, 8), 1e-9);
        EXPECT_NEAR(b.ncut_after, ncut_value(g, grouped, 8), 1e-9);
        EXPECT_GT(b.group_moves, 0u);
        EXPECT_LT(b.ncut_after, 0.9 * a.ncut_after) << "seed " << seed;
    }
}

TEST(Ncut, WideRadiusIsDeterministicAndNeverWorseThanUnrefined) {
    const NcutInput in = smooth_map(50, 44, 4, true);
    NcutParams p;
    p.k = 8;
    p.radius = 6;
    p.seed = 3;
    const NcutResult a = normalized_cut(in, p), b = normalized_cut(in, p);
    EXPECT_EQ(a.labels, b.labels);
    EXPECT_EQ(a.eigen_method, EigenMethod::lanczos);
    EXPECT_LE(a.ncut_value, a.ncut_before_refine + 1e-12);
    p.refine = false;
    const NcutResult c = normalized_cut(in, p);
    // Unrefined, the best rounding is kept; refined, the start that refines best, whose
    // rounding may be worse.
    EXPECT_LE(c.ncut_value, a.ncut_before_refine + 1e-12);
    EXPECT_NEAR(c.ncut_value, c.ncut_before_refine, 1e-12);
    EXPECT_LE(a.ncut_value, c.ncut_value + 1e-12);
    EXPECT_EQ(c.refine_moves, 0u);
}

TEST(Ncut, SmallIslandsJoinTheNearestSegmentInsteadOfTakingOne) {
    // A masked map: one large region of three value bands, and five 2 x 2 islands far from
    // it (cut off by masked pixels). Cutting off an island costs nothing, so without care the
    // relaxation spends segments on islands and leaves the large region whole.
    std::vector<int> truth;
    NcutInput in = planted_blocks(60, 40, 1, 3, truth);
    in.valid.assign(in.values.size(), 0);
    for (int y = 0; y < 30; ++y)
        for (int x = 0; x < 60; ++x) in.valid[static_cast<std::size_t>(y * 60 + x)] = 1;
    for (int island = 0; island < 5; ++island)
        for (int y = 35; y < 37; ++y)
            for (int x = 5 + 12 * island; x < 7 + 12 * island; ++x) in.valid[static_cast<std::size_t>(y * 60 + x)] = 1;
    NcutParams p;
    p.k = 3;
    p.sigma_i = 0.25;
    const NcutResult r = normalized_cut(in, p);
    EXPECT_EQ(r.detached_pixels, 20u);
    ASSERT_EQ(r.segment_sizes.size(), 3u);
    for (std::size_t s : r.segment_sizes) EXPECT_GT(s, 500u);  // the three bands, not islands
    std::vector<int> region_truth(truth.size(), -1);
    for (std::size_t i = 0; i < 30 * 60; ++i) region_truth[i] = truth[i];
    EXPECT_DOUBLE_EQ(test::adjusted_rand_index(region_truth, r.labels), 1.0);
    // Each island takes the segment of the region pixel nearest to it (straight above).
    for (int island = 0; island < 5; ++island)
        EXPECT_EQ(r.labels[static_cast<std::size_t>(35 * 60 + 5 + 12 * island)], r.labels[static_cast<std::size_t>(29 * 60 + 5 + 12 * island)]);
}
