#include "compute/rules/growing_components.hpp"

#include <algorithm>

namespace vistf {

GrowingComponents::GrowingComponents(const std::array<std::size_t, 3>& dims, const std::vector<std::uint8_t>& target,
                                     const std::vector<std::uint8_t>& where)
    : dims_(dims), target_(target), where_(where), parent_(dims[0] * dims[1] * dims[2], kNone), stats_(parent_.size()) {}

std::uint32_t GrowingComponents::find(std::uint32_t a) {
    while (parent_[a] != a) a = parent_[a] = parent_[parent_[a]];
    return a;
}

// As pick_component: the winner has the larger overlap, then the larger size, then the lower
// root (a component's root is its lowest voxel index, since join keeps the lower root).
bool GrowingComponents::better(std::uint32_t a, std::uint32_t b) const {
    const Stats &x = stats_[a], &y = stats_[b];
    if (x.overlap != y.overlap) return x.overlap > y.overlap;
    if (x.size != y.size) return x.size > y.size;
    return a < b;
}

void GrowingComponents::join(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    const std::uint32_t root = std::min(a, b), gone = std::max(a, b);
    parent_[gone] = root;
    stats_[root].size += stats_[gone].size;
    stats_[root].overlap += stats_[gone].overlap;
    stats_[root].on_slices += stats_[gone].on_slices;
    // The merged component holds at least what either part did, so it beats them both.
    if (best_ == gone || best_ == root || better(root, best_)) best_ = root;
}

void GrowingComponents::add(std::size_t i) {
    if (parent_[i] != kNone) return;
    const auto p = static_cast<std::uint32_t>(i);
    parent_[i] = p;
    stats_[i] = {1, target_.empty() ? 0u : target_[i] ? 1u : 0u, where_.empty() ? 0u : where_[i] ? 1u : 0u};
    if (best_ == kNone || better(p, best_)) best_ = p;
    const std::size_t nx = dims_[0], ny = dims_[1], nz = dims_[2];
    const std::size_t x = i % nx, y = (i / nx) % ny, z = i / (nx * ny);
    auto link = [&](std::size_t j) {
        if (parent_[j] != kNone) join(p, static_cast<std::uint32_t>(j));
    };
    if (x > 0) link(i - 1);
    if (x + 1 < nx) link(i + 1);
    if (y > 0) link(i - nx);
    if (y + 1 < ny) link(i + nx);
    if (z > 0) link(i - nx * ny);
    if (z + 1 < nz) link(i + nx * ny);
}

}  // namespace vistf
