#pragma once
// Greedy refinement of a discrete normalized cut on its graph: single nodes, then small
// groups of them, move to the neighbouring segment that lowers Ncut most, until no move
// helps. The spectral relaxation puts boundaries near the right place; this puts them on the
// graph's own minimum nearby, so the discretisation never loses Ncut to the rounding of
// eigenvectors.
#include <cstddef>
#include <vector>

namespace vistf {

class StencilGraph;

/// Sum over segments A of cut(A, V - A) / assoc(A, V) for node labels 0..k-1.
double ncut_value(const StencilGraph& w, const std::vector<int>& node_labels, int k);

struct RefineStats {
    int passes = 0;          ///< passes of single-node moves
    std::size_t moves = 0;   ///< moves of single nodes and of groups
    std::size_t group_moves = 0;
    double ncut_before = 0, ncut_after = 0;
};

/// Moves nodes between segments while Ncut falls (never empties a segment): single nodes
/// until none gains; then, with `group_moves`, the nodes of a segment within one tile of the
/// grid together (tiles of 8, 4 and 2 pixels a side), and single nodes again. Deterministic:
/// nodes and tiles are visited in order.
RefineStats refine_ncut(const StencilGraph& w, std::vector<int>& node_labels, int k, bool group_moves = true, int max_passes = 20);

}  // namespace vistf
