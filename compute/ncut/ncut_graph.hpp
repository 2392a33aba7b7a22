#pragma once
// The normalized cut's affinity graph on a regular grid, kept as a stencil: one float weight per
// pixel for each of the half-offsets (dx, dy) with dy > 0, or dy = 0 and dx > 0, of the disk
// 0 < |(dx, dy)| <= r. The other half follows from symmetry. A 256 x 256 map at r = 10 has
// 20 M directed edges; a CSR matrix of doubles would take 240 MB, this takes 41 MB, and its
// product with a vector streams each weight once, without index arrays.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace vistf {

struct NcutInput;
struct NcutParams;

/// A stored weight. Float, not half precision: half was 1.4x faster at r = 10, but weights
/// below 6e-5 lose their precision, and the nearly isolated pixels that hang by such weights
/// then split off as one-pixel segments (Ncut 1.24 became 3.19 on engine at r = 1, k = 55).
using StencilWeight = float;

class StencilGraph {
public:
    /// Nodes are the valid pixels (finite and unmasked), numbered in pixel order. sigma_i and
    /// sigma_x as used are those of the params, or their automatic values.
    StencilGraph(const NcutInput& input, const NcutParams& params);

    int nodes() const { return static_cast<int>(pixel_of_node_.size()); }
    double sigma_i() const { return sigma_i_; }
    double sigma_x() const { return sigma_x_; }
    int width() const { return width_; }
    int height() const { return height_; }
    /// The longest offset along x or y: nodes farther apart than this in either are not joined.
    int reach() const { return reach_; }
    const std::vector<int>& node_of_pixel() const { return node_of_pixel_; }
    const std::vector<int>& pixel_of_node() const { return pixel_of_node_; }
    /// Non-zero weights counted both ways (the nnz of W).
    std::size_t edges() const { return edges_; }
    /// Bytes held by the weights and the product's scratch vectors.
    std::size_t bytes() const;

    /// y = W x over nodes, on all cores (OpenMP: a persistent team, as a solver calls this
    /// thousands of times). Not re-entrant: it uses the graph's scratch vectors.
    void multiply(const double* x, double* y) const;
    /// Row sums of W.
    Eigen::VectorXd degrees() const;
    /// W as a sparse matrix (for the factorisation of shift-invert and for tests).
    Eigen::SparseMatrix<double> sparse() const;

    /// f(neighbour node, weight) for every edge of `node`.
    template <class F>
    void for_each_neighbour(int node, F&& f) const {
        const int p = pixel_of_node_[static_cast<std::size_t>(node)];
        const int x = p % width_, y = p / width_;
        for (std::size_t o = 0; o < offsets_.size(); ++o) {
            const int dx = offsets_[o].dx, dy = offsets_[o].dy;
            if (x + dx >= 0 && x + dx < width_ && y + dy < height_) {
                const double w = static_cast<double>(weights_[weight_row(y, o) + static_cast<std::size_t>(x)]);
                if (w != 0.0) f(node_of_pixel_[static_cast<std::size_t>(p + dy * width_ + dx)], w);
            }
            if (x - dx >= 0 && x - dx < width_ && y - dy >= 0) {
                const double w = static_cast<double>(weights_[weight_row(y - dy, o) + static_cast<std::size_t>(x - dx)]);
                if (w != 0.0) f(node_of_pixel_[static_cast<std::size_t>(p - dy * width_ - dx)], w);
            }
        }
    }
    /// f(node, neighbour node, weight) for every directed edge, nodes in order.
    template <class F>
    void for_each_edge(F&& f) const {
        for (int i = 0; i < nodes(); ++i) for_each_neighbour(i, [&](int j, double w) { f(i, j, w); });
    }

private:
    struct Offset {
        int dx, dy;
    };
    int width_ = 0, height_ = 0, reach_ = 0;
    double sigma_i_ = 0, sigma_x_ = 0;
    std::vector<int> node_of_pixel_, pixel_of_node_;
    std::vector<Offset> offsets_;
    /// [row][offset][column]: weight of the edge (p, p + offset), 0 if none. Row-major over
    /// offsets so that a product streams the weights in one sequence (one stream per offset
    /// was 1.4x slower at r = 10 on two cores).
    std::vector<StencilWeight> weights_;
    std::size_t weight_row(int row, std::size_t offset) const {
        return (static_cast<std::size_t>(row) * offsets_.size() + offset) * static_cast<std::size_t>(width_);
    }
    std::size_t edges_ = 0;
    mutable std::vector<double> x_pixels_;
    mutable std::vector<std::vector<double>> y_threads_;  ///< one output per thread
};

}  // namespace vistf
