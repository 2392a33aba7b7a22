#pragma once
// A recorded submission that is submitted again without being recorded again (the idea of
// Kompute's sequences): the Newton loop replays the same visibility dispatches for every new
// opacity table, which only changes a buffer's contents. Owns its command pool (so sequences
// on different threads do not share one), its command buffer and one reusable fence;
// submit() returns at once and await() blocks; optional GPU timestamps mark the ops.
#include <cstdint>
#include <functional>
#include <optional>

#include <vulkan/vulkan_raii.hpp>

#include "engine/gpu/context.hpp"
#include "engine/gpu/gpu_timer.hpp"

namespace vistf::gpu {

class Sequence {
public:
    /// `timestamps`: how many marks record() may place (0: none).
    explicit Sequence(const Context& ctx, std::uint32_t timestamps = 0);
    ~Sequence();
    Sequence(const Sequence&) = delete;
    Sequence& operator=(const Sequence&) = delete;

    /// Replaces what was recorded. `record` may call mark(cmd, i) for i < timestamps.
    void record(const std::function<void(vk::CommandBuffer)>& record);
    /// Submits what was recorded; throws std::logic_error when nothing was, or when the last
    /// submission has not been awaited.
    void submit();
    /// Waits for the last submission (no-op when none is in flight); throws DeviceError on failure.
    void await();
    void run() {
        submit();
        await();
    }
    bool in_flight() const { return in_flight_; }
    std::uint64_t submissions() const { return submissions_; }

    /// Writes timestamp `index` after all work recorded before it.
    void mark(vk::CommandBuffer cmd, std::uint32_t index) const;
    /// Seconds between marks a and b of the last awaited submission (nullopt: no timestamps).
    std::optional<double> seconds(std::uint32_t a, std::uint32_t b) const;

private:
    const Context& ctx_;
    vk::raii::CommandPool pool_{nullptr};
    vk::raii::CommandBuffer cmd_{nullptr};
    vk::raii::Fence fence_{nullptr};
    std::optional<GpuTimer> timer_;
    bool recorded_ = false, in_flight_ = false;
    std::uint64_t submissions_ = 0;
};

}  // namespace vistf::gpu
