#include "compute/ncut/ncut.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>


#include "compute/ncut/ncut_discretize.hpp"
#include "compute/ncut/ncut_graph.hpp"
#include "compute/ncut/ncut_refine.hpp"
#include "engine/util/errors.hpp"

namespace vistf {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Starts of the Yu-Shi discretisation: each costs ~20 products of the n x k embedding with a
// k x k rotation, so fewer as k grows; the refinement does the rest.
int automatic_restarts(int k) { return std::clamp(40 / std::max(1, k), 1, 4); }

// Parts of the graph below this share of its volume (lone bins, the islands of a masked
// histogram) do not get a segment of their own: cutting them off costs nothing, so the
// relaxation would spend segments on them (engine's masked histogram at r = 1, k = 10: nine
// islands of 12-23 bins and one segment of 42,723).
constexpr double kMinorVolume = 0.01;

// Graphs up to this many edges have every discretisation start refined (r <= 5 on a 256 x 256
// map: 5.2 M edges, 0.05 s a refinement); wider ones only the start that rounds best.
constexpr std::size_t kRefineEveryStartEdges = 8'000'000;

// Per node of g: 1 where its part is minor.
std::vector<char> minor_nodes(const StencilGraph& g, const Eigen::VectorXd& degree) {
    const std::vector<int> part = linked_parts(g, degree);
    std::vector<double> volume(static_cast<std::size_t>(g.nodes()), 0.0);
    double total = 0;
    for (int i = 0; i < g.nodes(); ++i) {
        volume[static_cast<std::size_t>(part[static_cast<std::size_t>(i)])] += degree[i];
        total += degree[i];
    }
    std::vector<char> minor(static_cast<std::size_t>(g.nodes()));
    for (int i = 0; i < g.nodes(); ++i) minor[static_cast<std::size_t>(i)] = volume[static_cast<std::size_t>(part[static_cast<std::size_t>(i)])] < kMinorVolume * total;
    return minor;
}

// The graph of `full` without its minor parts, if it has any and k segments still fit; the
// same sigmas (the automatic sigma_i is the full map's).
std::optional<StencilGraph> graph_without_minor_parts(const NcutInput& in, const NcutParams& p, const StencilGraph& full,
                                                      const Eigen::VectorXd& degree, std::size_t& detached) {
    const std::vector<char> minor = minor_nodes(full, degree);
    detached = static_cast<std::size_t>(std::count(minor.begin(), minor.end(), 1));
    if (detached == 0 || static_cast<int>(static_cast<std::size_t>(full.nodes()) - detached) < p.k) {
        detached = 0;
        return std::nullopt;
    }
    NcutInput kept = in;
    kept.valid.assign(in.values.size(), 0);
    for (std::size_t px = 0; px < in.values.size(); ++px) {
        const int node = full.node_of_pixel()[px];
        kept.valid[px] = node >= 0 && !minor[static_cast<std::size_t>(node)];
    }
    NcutParams kept_params = p;
    kept_params.sigma_i = full.sigma_i();
    kept_params.sigma_x = full.sigma_x();
    return std::optional<StencilGraph>(std::in_place, kept, kept_params);
}

// Labels of `part`'s nodes as labels of `full`'s nodes; the nodes missing from `part` take
// the nearest segment.
std::vector<int> labels_on_full_graph(const NcutInput& in, const StencilGraph& part, const std::vector<int>& part_labels,
                                      const StencilGraph& full) {
    std::vector<int> grid(in.values.size(), -1);
    for (std::size_t px = 0; px < grid.size(); ++px)
        if (const int node = part.node_of_pixel()[px]; node >= 0) grid[px] = part_labels[static_cast<std::size_t>(node)];
    fill_from_nearest(in.width, in.height, grid);
    std::vector<int> labels(static_cast<std::size_t>(full.nodes()), 0);
    for (std::size_t px = 0; px < grid.size(); ++px)
        if (const int node = full.node_of_pixel()[px]; node >= 0) labels[static_cast<std::size_t>(node)] = grid[px];
    return labels;
}

// Labels of a discretisation carried to the full graph and refined there.
struct Candidate {
    std::vector<int> labels;
    double ncut_before_refine = 0, ncut = 0;
    RefineStats refine;
};

Candidate finish_labels(const NcutInput& in, const StencilGraph* major, const StencilGraph& full, std::vector<int> labels, const NcutParams& p,
                        double& refine_seconds) {
    Candidate c;
    c.labels = major ? labels_on_full_graph(in, *major, labels, full) : std::move(labels);
    if (p.refine) {
        const auto tr = Clock::now();
        c.refine = refine_ncut(full, c.labels, p.k);
        c.ncut_before_refine = c.refine.ncut_before;
        c.ncut = c.refine.ncut_after;
        refine_seconds += since(tr);
    } else {
        c.ncut_before_refine = c.ncut = ncut_value(full, c.labels, p.k);
    }
    return c;
}

}  // namespace

void fill_from_nearest(int width, int height, std::vector<int>& grid_labels) {
    std::vector<int> queue;
    queue.reserve(grid_labels.size());
    for (std::size_t i = 0; i < grid_labels.size(); ++i)
        if (grid_labels[i] >= 0) queue.push_back(static_cast<int>(i));
    for (std::size_t head = 0; head < queue.size(); ++head) {
        const int p = queue[head], x = p % width, y = p / width;
        const int next[4] = {x > 0 ? p - 1 : -1, x + 1 < width ? p + 1 : -1, y > 0 ? p - width : -1, y + 1 < height ? p + width : -1};
        for (int q : next)
            if (q >= 0 && grid_labels[static_cast<std::size_t>(q)] < 0) {
                grid_labels[static_cast<std::size_t>(q)] = grid_labels[static_cast<std::size_t>(p)];
                queue.push_back(q);
            }
    }
}


Eigen::SparseMatrix<double> ncut_affinity(const NcutInput& in, const NcutParams& p, std::vector<int>& node_of_pixel, double& sigma_i,
                                          double& sigma_x) {
    const StencilGraph g(in, p);
    node_of_pixel = g.node_of_pixel();
    sigma_i = g.sigma_i();
    sigma_x = g.sigma_x();
    return g.sparse();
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
    if (p.restarts < 0 || p.restarts > 1000) throw InvalidParameter("restarts", p.restarts, "0 (automatic) to 1000");
    NcutResult res;
    progress.report("ncut affinity", 0);
    const StencilGraph full(in, p);
    const int n_full = full.nodes();
    res.sigma_i = full.sigma_i();
    res.sigma_x = full.sigma_x();
    res.edges = full.edges();
    res.graph_bytes = full.bytes();
    res.invalid_pixels = in.values.size() - static_cast<std::size_t>(n_full);
    if (n_full == 0) throw InvalidParameter("the map", "no valid pixels", "at least one valid (finite, unmasked) pixel");
    if (p.k > n_full) throw InvalidParameter("k", p.k, "1.." + std::to_string(n_full) + " (the valid pixels)");
    // The segments are cut on the graph without its minor parts, which then join the
    // nearest segment.
    const Eigen::VectorXd full_degrees = full.degrees();
    std::optional<StencilGraph> major;
    if (p.k > 1) major = graph_without_minor_parts(in, p, full, full_degrees, res.detached_pixels);
    if (major) res.graph_bytes += major->bytes();
    const StencilGraph& graph = major ? *major : full;
    const int n = graph.nodes();
    res.peak_memory_bytes = res.graph_bytes;
    res.timings_s.affinity = since(t0);
    progress.report("ncut affinity", 1);
    progress.throw_if_cancelled("ncut");

    std::vector<int> node_labels(static_cast<std::size_t>(n), 0);
    const auto keep = [&](Candidate c) {
        node_labels = std::move(c.labels);
        res.ncut_before_refine = c.ncut_before_refine;
        res.refine_moves = c.refine.moves;
        res.refine_group_moves = c.refine.group_moves;
        res.refine_passes = c.refine.passes;
    };
    if (p.k > 1) {
        if (p.method == NcutParams::Method::multiclass) {
            const auto te = Clock::now();
            progress.report("ncut eigenvectors", 0);
            WeightOperator op;
            op.n = n;
            op.edges = graph.edges();
            op.multiply = [&graph](const double* x, double* y) { graph.multiply(x, y); };
            op.sparse = [&graph] { return graph.sparse(); };
            const Eigen::VectorXd degrees = major ? major->degrees() : full_degrees;
            op.parts = separated_parts(graph, degrees, p.tolerance);
            const NcutEigen eig = leading_eigenvectors(op, degrees, EigenRequest{p.k, p.seed, p.tolerance, p.eigen_method});
            res.separated_parts = eig.separated_parts;
            res.timings_s.eigen = since(te);
            progress.report("ncut eigenvectors", 1);
            progress.throw_if_cancelled("ncut");
            res.eigenvalues.assign(eig.values.data(), eig.values.data() + eig.values.size());
            res.eigen_iterations = eig.iterations;
            res.eigen_method = eig.method;
            res.eigen_matvecs = eig.matvecs;
            res.filter_degree = eig.filter_degree;
            res.eigen_residual = eig.max_residual;
            res.predicted_factor_nonzeros = eig.predicted_factor_nonzeros;
            res.eigen_note = eig.note;
            res.peak_memory_bytes = std::max(res.peak_memory_bytes, res.graph_bytes + eig.bytes);
            res.restarts = p.restarts > 0 ? p.restarts : automatic_restarts(p.k);
            // Each start is refined before they are compared where refining is cheap: the
            // start that rounds best is not always the one that refines best (tooth, r = 5,
            // k = 10: the best rounding refines to 0.28620, another start to 0.28606). On
            // wider graphs a refinement costs more than the eigenvectors (engine, r = 10:
            // 0.45 s each), so there the best rounding alone is refined.
            const bool refine_each = full.edges() <= kRefineEveryStartEdges;
            Candidate chosen;
            chosen.ncut = INFINITY;
            std::vector<int> best_rounding;
            double best_rounded = INFINITY;
            for (int r = 0; r < res.restarts; ++r) {
                progress.report("ncut discretisation", static_cast<double>(r) / res.restarts);
                progress.throw_if_cancelled("ncut");
                const auto td = Clock::now();
                std::vector<int> labels = discretize_multiclass(eig, p.seed + static_cast<std::uint32_t>(r));
                res.timings_s.discretize += since(td);
                if (refine_each) {
                    Candidate c = finish_labels(in, major ? &*major : nullptr, full, std::move(labels), p, res.timings_s.refine);
                    if (c.ncut < chosen.ncut) chosen = std::move(c);
                } else if (const double v = ncut_value(graph, labels, p.k); v < best_rounded) {
                    best_rounded = v;
                    best_rounding = std::move(labels);
                }
            }
            if (!refine_each) chosen = finish_labels(in, major ? &*major : nullptr, full, std::move(best_rounding), p, res.timings_s.refine);
            keep(std::move(chosen));
            res.peak_memory_bytes = std::max(res.peak_memory_bytes, res.graph_bytes + eig.bytes +
                                                                         static_cast<std::size_t>(n) * static_cast<std::size_t>(3 * p.k) * sizeof(double));
        } else {
            progress.report("ncut recursive cuts", 0);
            RecursiveTimings rt;
            const Eigen::SparseMatrix<double> w = graph.sparse();
            res.peak_memory_bytes += static_cast<std::size_t>(w.nonZeros()) * (sizeof(double) + sizeof(int));
            std::vector<int> labels = recursive_two_way(w, p.k, p.seed, p.tolerance, rt);
            res.timings_s.eigen = rt.eigen;
            res.timings_s.discretize = rt.discretize;
            keep(finish_labels(in, major ? &*major : nullptr, full, std::move(labels), p, res.timings_s.refine));
        }
    }
    // Relabel by first appearance in pixel order, so labels are stable and compact.
    std::vector<int> remap(static_cast<std::size_t>(p.k), -1);
    int next = 0;
    res.labels.assign(in.values.size(), -1);
    for (std::size_t i = 0; i < in.values.size(); ++i) {
        const int node = full.node_of_pixel()[i];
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
    res.ncut_value = ncut_value(full, relabelled, next);
    res.timings_s.total = since(t0);
    return res;
}

}  // namespace vistf
