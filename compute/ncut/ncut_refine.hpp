#pragma once
// Greedy refinement of a discrete normalized cut on its graph: single nodes move to the
// neighbouring segment that lowers Ncut most, pass after pass, until no move helps. The
// spectral relaxation puts boundaries near the right place; this puts them on the graph's
// own minimum nearby, so the discretisation never loses Ncut to the rounding of eigenvectors.
#include <cstddef>
#include <vector>

namespace vistf {

class StencilGraph;

/// Sum over segments A of cut(A, V - A) / assoc(A, V) for node labels 0..k-1.
double ncut_value(const StencilGraph& w, const std::vector<int>& node_labels, int k);

struct RefineStats {
    int passes = 0;
    std::size_t moves = 0;
};

/// Moves nodes between segments while Ncut falls (never empties a segment). Deterministic:
/// nodes are visited in order.
RefineStats refine_ncut(const StencilGraph& w, std::vector<int>& node_labels, int k, int max_passes = 20);

}  // namespace vistf
