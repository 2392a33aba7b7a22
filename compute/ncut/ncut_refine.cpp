#include "compute/ncut/ncut_refine.hpp"

#include "compute/ncut/ncut_graph.hpp"

#include <algorithm>
#include <climits>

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

// Tile sides of the group moves, coarse to fine. One round of them found nearly all that
// three rounds did (engine masked, r = 5, k = 55: Ncut 4.6564 against 4.6537), at a third of
// the cost.
constexpr int kBlocks[] = {8, 4, 2};

double ncut_of(const SegmentSums& s) {
    double v = 0;
    for (std::size_t a = 0; a < s.assoc.size(); ++a)
        if (s.assoc[a] > 0) v += 1.0 - ratio(s.within[a], s.assoc[a]);
    return v;
}

// The partition being refined, with the sums that make a move's gain O(its edges).
struct Partition {
    std::vector<int>& labels;
    SegmentSums sums;
    std::vector<double> degree;
    std::vector<std::size_t> members;
    std::vector<double> link;  // w(moving set, segment), zero between uses
    std::vector<int> touched;  // segments with a non-zero link

    Partition(const StencilGraph& w, std::vector<int>& l, int k) : labels(l), members(static_cast<std::size_t>(k), 0), link(static_cast<std::size_t>(k), 0.0) {
        sums = segment_sums(w, labels, k, degree);
        for (int a : labels) ++members[static_cast<std::size_t>(a)];
    }
    void add_link(int segment, double weight) {
        if (link[static_cast<std::size_t>(segment)] == 0.0) touched.push_back(segment);
        link[static_cast<std::size_t>(segment)] += weight;
    }
    void clear_links() {
        for (int b : touched) link[static_cast<std::size_t>(b)] = 0.0;
        touched.clear();
    }
    // The segment a set in segment a, of volume `volume` and internal weight `inside`
    // (ordered pairs), should move to for the largest fall in Ncut, or -1. Needs its links.
    int best_move(int a, double volume, double inside, double& new_within_b) const {
        const std::size_t ua = static_cast<std::size_t>(a);
        const double base_a = ratio(sums.within[ua], sums.assoc[ua]);
        const double left_a = ratio(sums.within[ua] - 2 * link[ua] + inside, sums.assoc[ua] - volume);
        double best_gain = 1e-12;
        int best = -1;
        for (int b : touched) {
            if (b == a) continue;
            const std::size_t ub = static_cast<std::size_t>(b);
            const double within_b = sums.within[ub] + 2 * link[ub] + inside;
            const double gain = left_a + ratio(within_b, sums.assoc[ub] + volume) - base_a - ratio(sums.within[ub], sums.assoc[ub]);
            if (gain > best_gain) {
                best_gain = gain;
                best = b;
                new_within_b = within_b;
            }
        }
        return best;
    }
    void move(const std::vector<int>& set, int a, int b, double volume, double inside, double new_within_b) {
        const std::size_t ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
        sums.within[ua] -= 2 * link[ua] - inside;
        sums.assoc[ua] -= volume;
        sums.within[ub] = new_within_b;
        sums.assoc[ub] += volume;
        members[ua] -= set.size();
        members[ub] += set.size();
        for (int i : set) labels[static_cast<std::size_t>(i)] = b;
    }
};

// Per node: 1 where a node of another segment lies within the graph's reach along x and y
// (a square around the disk of neighbours). Only such nodes, and groups holding one, can
// gain by moving; inside a segment, which is most of the map, nothing needs a visit. The
// minimum and maximum label over the square, separably: O(pixels x reach).
std::vector<char> near_boundary(const StencilGraph& w, const std::vector<int>& labels) {
    const int width = w.width(), height = w.height(), r = w.reach();
    const std::size_t n_pix = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    std::vector<int> lo(n_pix, INT_MAX), hi(n_pix, INT_MIN), row_lo(n_pix), row_hi(n_pix);
    for (int i = 0; i < w.nodes(); ++i) {
        const std::size_t px = static_cast<std::size_t>(w.pixel_of_node()[static_cast<std::size_t>(i)]);
        lo[px] = hi[px] = labels[static_cast<std::size_t>(i)];
    }
    const auto at = [width](int x, int y) { return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x); };
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            int a = INT_MAX, b = INT_MIN;
            for (int u = std::max(0, x - r); u <= std::min(width - 1, x + r); ++u) {
                a = std::min(a, lo[at(u, y)]);
                b = std::max(b, hi[at(u, y)]);
            }
            row_lo[at(x, y)] = a;
            row_hi[at(x, y)] = b;
        }
    std::vector<char> near(static_cast<std::size_t>(w.nodes()), 0);
    for (int i = 0; i < w.nodes(); ++i) {
        const int px = w.pixel_of_node()[static_cast<std::size_t>(i)], x = px % width, y = px / width;
        int a = INT_MAX, b = INT_MIN;
        for (int v = std::max(0, y - r); v <= std::min(height - 1, y + r); ++v) {
            a = std::min(a, row_lo[at(x, v)]);
            b = std::max(b, row_hi[at(x, v)]);
        }
        near[static_cast<std::size_t>(i)] = a != b;
    }
    return near;
}

// Marks a node and its neighbours: those that can gain after it moved.
void mark_around(const StencilGraph& w, int node, std::vector<char>& marks) {
    marks[static_cast<std::size_t>(node)] = 1;
    w.for_each_neighbour(node, [&](int j, double) { marks[static_cast<std::size_t>(j)] = 1; });
}

// Single-node moves, pass after pass, starting from the `active` nodes; only nodes next to a
// move can gain in the next pass.
std::size_t node_passes(const StencilGraph& w, Partition& part, std::vector<char> active, int max_passes, int& passes) {
    std::vector<char> next(static_cast<std::size_t>(w.nodes()), 0);
    std::vector<int> one(1);
    std::size_t total = 0;
    for (int pass = 0; pass < max_passes; ++pass) {
        ++passes;
        std::size_t moves = 0;
        for (int i = 0; i < w.nodes(); ++i) {
            if (!active[static_cast<std::size_t>(i)]) continue;
            const int a = part.labels[static_cast<std::size_t>(i)];
            w.for_each_neighbour(i, [&](int j, double wij) { part.add_link(part.labels[static_cast<std::size_t>(j)], wij); });
            const double di = part.degree[static_cast<std::size_t>(i)];
            double within_b = 0;
            const int b = part.members[static_cast<std::size_t>(a)] > 1 && di > 0 ? part.best_move(a, di, 0.0, within_b) : -1;
            if (b >= 0) {
                one[0] = i;
                part.move(one, a, b, di, 0.0, within_b);
                ++moves;
                mark_around(w, i, next);
            }
            part.clear_links();
        }
        total += moves;
        if (moves == 0) break;
        active.swap(next);
        std::fill(next.begin(), next.end(), 0);
    }
    return total;
}

// Moves of whole groups: the nodes of one segment inside one block x block tile of the grid.
// A band of nodes along a misplaced boundary links to itself as strongly as to its segment,
// so no single node of it gains by moving; the band as a whole can. Marks the nodes that
// moved and their neighbours in `moved`.
std::size_t block_pass(const StencilGraph& w, Partition& part, int block, std::vector<char>& moved) {
    const std::vector<char> near = near_boundary(w, part.labels);
    std::vector<char> in_set(static_cast<std::size_t>(w.nodes()), 0);
    std::vector<int> tile, set;
    std::size_t moves = 0;
    for (int by = 0; by < w.height(); by += block)
        for (int bx = 0; bx < w.width(); bx += block) {
            tile.clear();
            for (int y = by; y < std::min(by + block, w.height()); ++y)
                for (int x = bx; x < std::min(bx + block, w.width()); ++x)
                    if (const int node = w.node_of_pixel()[static_cast<std::size_t>(y) * static_cast<std::size_t>(w.width()) + static_cast<std::size_t>(x)]; node >= 0)
                        tile.push_back(node);
            std::stable_sort(tile.begin(), tile.end(), [&](int i, int j) { return part.labels[static_cast<std::size_t>(i)] < part.labels[static_cast<std::size_t>(j)]; });
            for (std::size_t first = 0; first < tile.size();) {
                const int a = part.labels[static_cast<std::size_t>(tile[first])];
                std::size_t last = first;
                while (last < tile.size() && part.labels[static_cast<std::size_t>(tile[last])] == a) ++last;
                set.assign(tile.begin() + static_cast<std::ptrdiff_t>(first), tile.begin() + static_cast<std::ptrdiff_t>(last));
                first = last;
                if (part.members[static_cast<std::size_t>(a)] <= set.size()) continue;  // never empty a segment
                if (std::none_of(set.begin(), set.end(), [&](int i) { return near[static_cast<std::size_t>(i)]; })) continue;
                for (int i : set) in_set[static_cast<std::size_t>(i)] = 1;
                double volume = 0, inside = 0;
                for (int i : set) {
                    volume += part.degree[static_cast<std::size_t>(i)];
                    w.for_each_neighbour(i, [&](int j, double wij) {
                        part.add_link(part.labels[static_cast<std::size_t>(j)], wij);
                        if (in_set[static_cast<std::size_t>(j)]) inside += wij;
                    });
                }
                double within_b = 0;
                const int b = volume > 0 ? part.best_move(a, volume, inside, within_b) : -1;
                if (b >= 0) {
                    part.move(set, a, b, volume, inside, within_b);
                    ++moves;
                    for (int i : set) mark_around(w, i, moved);
                }
                part.clear_links();
                for (int i : set) in_set[static_cast<std::size_t>(i)] = 0;
            }
        }
    return moves;
}

}  // namespace

double ncut_value(const StencilGraph& w, const std::vector<int>& labels, int k) {
    std::vector<double> degree;
    return ncut_of(segment_sums(w, labels, k, degree));
}

RefineStats refine_ncut(const StencilGraph& w, std::vector<int>& labels, int k, bool group_moves, int max_passes) {
    Partition part(w, labels, k);
    RefineStats stats;
    stats.ncut_before = ncut_of(part.sums);
    stats.moves = node_passes(w, part, near_boundary(w, labels), max_passes, stats.passes);
    if (group_moves) {
        // One round of group moves, coarse to fine, then single nodes again where groups moved.
        std::vector<char> moved(static_cast<std::size_t>(w.nodes()), 0);
        for (int block : kBlocks) stats.group_moves += block_pass(w, part, block, moved);
        if (stats.group_moves > 0) stats.moves += node_passes(w, part, std::move(moved), max_passes, stats.passes);
    }
    stats.ncut_after = ncut_of(part.sums);  // kept up to date move by move
    return stats;
}

}  // namespace vistf
