#pragma once
// GPU-side timing with timestamp queries: mark(cmd, i) writes timestamp i after all prior
// work; seconds(a, b) reads the interval once the submission has completed.
#include <optional>

#include "engine/gpu/context.hpp"

namespace vistf::gpu {

class GpuTimer {
public:
    GpuTimer(const Context& ctx, std::uint32_t marks);
    /// False when the queue has no timestamp support; then marks are no-ops.
    bool supported() const { return supported_; }
    /// Must be recorded before the first mark of a submission.
    void reset(vk::CommandBuffer cmd) const;
    void mark(vk::CommandBuffer cmd, std::uint32_t index) const;
    /// Seconds between marks a and b of the last completed submission.
    std::optional<double> seconds(std::uint32_t a, std::uint32_t b) const;

private:
    std::uint32_t marks_;
    bool supported_ = false;
    double period_ns_ = 1;
    std::uint64_t mask_ = ~0ull;
    vk::raii::QueryPool pool_{nullptr};
};

}  // namespace vistf::gpu
