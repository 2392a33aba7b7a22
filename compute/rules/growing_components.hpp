#pragma once
// The 6-connected components of a mask that only grows, voxel by voxel, with the component
// pick_component (refinement.hpp) would choose kept up to date: the largest overlap with a
// target, then the largest size, then the lowest voxel index. The refinement's searches (the
// threshold t from high to low, n_sel2D from 1 up) each grow one mask, so one pass replaces a
// full labelling per candidate.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace vistf {

class GrowingComponents {
public:
    struct Stats {
        std::uint32_t size = 0;
        std::uint32_t overlap = 0;    ///< voxels of the target
        std::uint32_t on_slices = 0;  ///< voxels where `where` is 1
    };

    /// `target` and `where` may be empty (no overlap, nothing on slices).
    GrowingComponents(const std::array<std::size_t, 3>& dims, const std::vector<std::uint8_t>& target, const std::vector<std::uint8_t>& where);

    /// Voxel i joins the mask (once; adding it again does nothing).
    void add(std::size_t i);
    bool empty() const { return best_ == kNone; }
    /// Of the chosen component; all zero while the mask is empty.
    Stats best() const { return empty() ? Stats{} : stats_[best_]; }

private:
    static constexpr std::uint32_t kNone = 0xffffffffu;
    std::uint32_t find(std::uint32_t a);
    void join(std::uint32_t a, std::uint32_t b);
    bool better(std::uint32_t a, std::uint32_t b) const;  // roots: would a be chosen over b?

    std::array<std::size_t, 3> dims_;
    const std::vector<std::uint8_t>& target_;
    const std::vector<std::uint8_t>& where_;
    std::vector<std::uint32_t> parent_;  // kNone: not in the mask
    std::vector<Stats> stats_;           // valid at roots
    std::uint32_t best_ = kNone;
};

}  // namespace vistf
