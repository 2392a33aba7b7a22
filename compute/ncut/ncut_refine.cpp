#include "compute/ncut/ncut_refine.hpp"

#include "compute/ncut/ncut_graph.hpp"

#include <omp.h>

namespace vistf {

namespace {

// Per segment: within = sum of w_ij over ordered pairs inside it, assoc = sum of degrees.
// Ncut = k - sum within / assoc.
struct SegmentSums {
    std::vector<double> within, assoc;
};

SegmentSums segment_sums(const StencilGraph& w, const std::vector<int>& labels, int k, std::vector<double>& degree) {
    const std::size_t ks = static_cast<std::size_t>(k);
    SegmentSums s{std::vector<double>(ks, 0.0), std::vector<double>(ks, 0.0)};
    degree.assign(static_cast<std::size_t>(w.nodes()), 0.0);
    // One pass over every edge, on all cores; each thread sums its nodes' segments privately,
    // and the threads' sums are added in thread order (the same result on every run).
    std::vector<std::vector<double>> per_thread(static_cast<std::size_t>(omp_get_max_threads()) * 2, std::vector<double>(ks, 0.0));
#pragma omp parallel
    {
        std::vector<double>& within = per_thread[2 * static_cast<std::size_t>(omp_get_thread_num())];
        std::vector<double>& assoc = per_thread[2 * static_cast<std::size_t>(omp_get_thread_num()) + 1];
#pragma omp for schedule(static)
        for (int i = 0; i < w.nodes(); ++i) {
            const int a = labels[static_cast<std::size_t>(i)];
            double d = 0, in = 0;
            w.for_each_neighbour(i, [&](int j, double wij) {
                d += wij;
                if (labels[static_cast<std::size_t>(j)] == a) in += wij;
            });
            degree[static_cast<std::size_t>(i)] = d;
            within[static_cast<std::size_t>(a)] += in;
            assoc[static_cast<std::size_t>(a)] += d;
        }
    }
    for (std::size_t t = 0; t < per_thread.size(); t += 2)
        for (std::size_t c = 0; c < ks; ++c) {
            s.within[c] += per_thread[t][c];
            s.assoc[c] += per_thread[t + 1][c];
        }
    return s;
}

double ratio(double within, double assoc) { return assoc > 0 ? within / assoc : 0.0; }

}  // namespace

double ncut_value(const StencilGraph& w, const std::vector<int>& labels, int k) {
    std::vector<double> degree;
    const SegmentSums s = segment_sums(w, labels, k, degree);
    double v = 0;
    for (int a = 0; a < k; ++a)
        if (s.assoc[static_cast<std::size_t>(a)] > 0) v += 1.0 - ratio(s.within[static_cast<std::size_t>(a)], s.assoc[static_cast<std::size_t>(a)]);
    return v;
}

RefineStats refine_ncut(const StencilGraph& w, std::vector<int>& labels, int k, int max_passes) {
    std::vector<double> degree;
    SegmentSums s = segment_sums(w, labels, k, degree);
    std::vector<std::size_t> members(static_cast<std::size_t>(k), 0);
    for (int l : labels) ++members[static_cast<std::size_t>(l)];
    std::vector<double> link(static_cast<std::size_t>(k), 0.0);  // w(i, segment), per visited node
    std::vector<int> touched;
    RefineStats stats;
    // Only nodes next to a move can gain in the next pass: the first pass visits all.
    std::vector<char> active(static_cast<std::size_t>(w.nodes()), 1), next(static_cast<std::size_t>(w.nodes()), 0);
    for (; stats.passes < max_passes;) {
        ++stats.passes;
        std::size_t moves = 0;
        for (int i = 0; i < w.nodes(); ++i) {
            if (!active[static_cast<std::size_t>(i)]) continue;
            const int a = labels[static_cast<std::size_t>(i)];
            touched.clear();
            bool boundary = false;
            w.for_each_neighbour(i, [&](int j, double wij) {
                const int b = labels[static_cast<std::size_t>(j)];
                if (link[static_cast<std::size_t>(b)] == 0.0) touched.push_back(b);
                link[static_cast<std::size_t>(b)] += wij;
                boundary |= b != a;
            });
            const double di = degree[static_cast<std::size_t>(i)];
            if (boundary && members[static_cast<std::size_t>(a)] > 1 && di > 0) {
                const std::size_t ua = static_cast<std::size_t>(a);
                const double wa = link[ua];
                const double base_a = ratio(s.within[ua], s.assoc[ua]), left_a = ratio(s.within[ua] - 2 * wa, s.assoc[ua] - di);
                double best_gain = 1e-12, best_within = 0;
                int best = -1;
                for (int b : touched) {
                    if (b == a) continue;
                    const std::size_t ub = static_cast<std::size_t>(b);
                    const double within_b = s.within[ub] + 2 * link[ub];
                    const double gain = left_a + ratio(within_b, s.assoc[ub] + di) - base_a - ratio(s.within[ub], s.assoc[ub]);
                    if (gain > best_gain) {
                        best_gain = gain;
                        best = b;
                        best_within = within_b;
                    }
                }
                if (best >= 0) {
                    const std::size_t ub = static_cast<std::size_t>(best);
                    s.within[ua] -= 2 * wa;
                    s.assoc[ua] -= di;
                    s.within[ub] = best_within;
                    s.assoc[ub] += di;
                    --members[ua];
                    ++members[ub];
                    labels[static_cast<std::size_t>(i)] = best;
                    ++moves;
                    next[static_cast<std::size_t>(i)] = 1;
                    w.for_each_neighbour(i, [&](int j, double) { next[static_cast<std::size_t>(j)] = 1; });
                }
            }
            for (int b : touched) link[static_cast<std::size_t>(b)] = 0.0;
        }
        stats.moves += moves;
        if (moves == 0) break;
        active.swap(next);
        std::fill(next.begin(), next.end(), 0);
    }
    return stats;
}

}  // namespace vistf
