#include "compute/ncut/ncut_graph.hpp"

#include <algorithm>
#include <cmath>

#include <omp.h>

#include "compute/ncut/ncut.hpp"

namespace vistf {

namespace {
// y[c] += w[c] * x[c] over [c0, c1) (vectorised by the compiler).
void add_weighted_row(const StencilWeight* w, const double* x, double* y, int c0, int c1) {
    for (int c = c0; c < c1; ++c) y[c] += static_cast<double>(w[c]) * x[c];
}
}  // namespace

StencilGraph::StencilGraph(const NcutInput& in, const NcutParams& p) : width_(in.width), height_(in.height) {
    const std::size_t n_pix = static_cast<std::size_t>(in.width) * in.height;
    node_of_pixel_.assign(n_pix, -1);
    float lo = INFINITY, hi = -INFINITY;
    for (std::size_t i = 0; i < n_pix; ++i) {
        const bool ok = std::isfinite(in.values[i]) && (in.valid.empty() || in.valid[i]);
        if (!ok) continue;
        node_of_pixel_[i] = static_cast<int>(pixel_of_node_.size());
        pixel_of_node_.push_back(static_cast<int>(i));
        lo = std::min(lo, in.values[i]);
        hi = std::max(hi, in.values[i]);
    }
    sigma_i_ = p.sigma_i > 0 ? p.sigma_i : (hi > lo ? 0.1 * (hi - lo) : 1.0);
    sigma_x_ = p.sigma_x > 0 ? p.sigma_x : p.radius;
    const int r = static_cast<int>(std::floor(p.radius));
    reach_ = r;
    for (int dy = 0; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx)
            if ((dy > 0 || dx > 0) && dx * dx + dy * dy <= p.radius * p.radius) offsets_.push_back({dx, dy});
    weights_.assign(offsets_.size() * n_pix, 0.0f);
    const double inv_si2 = 1.0 / (sigma_i_ * sigma_i_), inv_sx2 = 1.0 / (sigma_x_ * sigma_x_);
    std::size_t edges = 0;
#pragma omp parallel for schedule(dynamic) reduction(+ : edges)
    for (std::size_t o = 0; o < offsets_.size(); ++o) {
        const int dx = offsets_[o].dx, dy = offsets_[o].dy;
        const double spatial = std::exp(-(dx * dx + dy * dy) * inv_sx2);
        for (int y = 0; y + dy < height_; ++y) {
            StencilWeight* w = weights_.data() + weight_row(y, o);
            for (int x = std::max(0, -dx); x < std::min(width_, width_ - dx); ++x) {
                const std::size_t a = static_cast<std::size_t>(y) * width_ + x, b = a + static_cast<std::size_t>(dy * width_ + dx);
                if (node_of_pixel_[a] < 0 || node_of_pixel_[b] < 0) continue;
                const double df = static_cast<double>(in.values[a]) - in.values[b];
                w[x] = static_cast<float>(std::exp(-df * df * inv_si2) * spatial);
                edges += w[x] != 0.0f ? 2 : 0;
            }
        }
    }
    edges_ = edges;
    x_pixels_.assign(n_pix, 0.0);
    y_threads_.assign(static_cast<std::size_t>(std::clamp(omp_get_max_threads(), 1, std::max(1, height_))), std::vector<double>(n_pix, 0.0));
}

std::size_t StencilGraph::bytes() const {
    return weights_.size() * sizeof(StencilWeight) + x_pixels_.size() * (1 + y_threads_.size()) * sizeof(double) +
           (node_of_pixel_.size() + pixel_of_node_.size()) * sizeof(int);
}

void StencilGraph::multiply(const double* x, double* y) const {
    const std::size_t n_pix = node_of_pixel_.size();
    const int n = nodes();
    // Without masked pixels, nodes are pixels: no scatter into the grid.
    const bool dense = static_cast<std::size_t>(n) == n_pix;
    if (!dense)
        for (int i = 0; i < n; ++i) x_pixels_[static_cast<std::size_t>(pixel_of_node_[static_cast<std::size_t>(i)])] = x[i];
    const double* xp = dense ? x : x_pixels_.data();
    const int threads = static_cast<int>(y_threads_.size());
    // Each weight is read once: the edge (q, q + o) adds to both ends. Threads take bands of
    // source rows and write into their own output vector (an edge's far end may lie in the
    // next band), summed at the end. The weights stream once per product, in storage order;
    // the vectors stay in cache. (Tried: the gather form, a chunk of outputs held in
    // registers across all offsets: 2x slower at r = 10, its ~300 weight streams per chunk
    // overflow L1.)
#pragma omp parallel for schedule(static) num_threads(threads)
    for (int t = 0; t < threads; ++t) {
        double* yp = y_threads_[static_cast<std::size_t>(t)].data();
        std::fill(yp, yp + n_pix, 0.0);
        const int row0 = height_ * t / threads, row1 = height_ * (t + 1) / threads;
        for (int row = row0; row < row1; ++row)
            for (std::size_t o = 0; o < offsets_.size(); ++o) {
                const int dx = offsets_[o].dx, dy = offsets_[o].dy;
                if (row + dy >= height_) continue;
                const int c0 = std::max(0, -dx), c1 = std::min(width_, width_ - dx);
                // Both offsets are >= 0: dx < 0 comes with dy > 0.
                const std::ptrdiff_t here = static_cast<std::ptrdiff_t>(row) * width_, there = here + static_cast<std::ptrdiff_t>(dy) * width_ + dx;
                const StencilWeight* w = weights_.data() + weight_row(row, o);
                // Two passes: with dy = 0 one loop would carry a dependence through y.
                add_weighted_row(w, xp + there, yp + here, c0, c1);
                add_weighted_row(w, xp + here, yp + there, c0, c1);
            }
    }
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; ++i) {
        const std::size_t p = dense ? static_cast<std::size_t>(i) : static_cast<std::size_t>(pixel_of_node_[static_cast<std::size_t>(i)]);
        double sum = 0;
        for (const auto& yt : y_threads_) sum += yt[p];
        y[i] = sum;
    }
}

Eigen::VectorXd StencilGraph::degrees() const {
    Eigen::VectorXd ones = Eigen::VectorXd::Ones(nodes()), d(nodes());
    multiply(ones.data(), d.data());
    return d;
}

Eigen::SparseMatrix<double> StencilGraph::sparse() const {
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(edges_);
    for_each_edge([&](int a, int b, double w) { t.emplace_back(a, b, w); });
    Eigen::SparseMatrix<double> m(nodes(), nodes());
    m.setFromTriplets(t.begin(), t.end());
    return m;
}

}  // namespace vistf
