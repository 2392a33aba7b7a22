#include "engine/gpu/gpu_timer.hpp"

namespace vistf::gpu {

GpuTimer::GpuTimer(const Context& ctx, std::uint32_t marks) : marks_(marks) {
    const auto families = ctx.physical().getQueueFamilyProperties();
    const std::uint32_t bits = families[ctx.queue_family()].timestampValidBits;
    supported_ = bits > 0 && ctx.limits().timestampPeriod > 0;
    if (!supported_) return;
    period_ns_ = ctx.limits().timestampPeriod;
    mask_ = bits >= 64 ? ~0ull : ((1ull << bits) - 1);
    pool_ = vk::raii::QueryPool(ctx.device(), vk::QueryPoolCreateInfo{.queryType = vk::QueryType::eTimestamp, .queryCount = marks});
}

void GpuTimer::reset(vk::CommandBuffer cmd) const {
    if (supported_) cmd.resetQueryPool(*pool_, 0, marks_);
}

void GpuTimer::mark(vk::CommandBuffer cmd, std::uint32_t index) const {
    if (supported_) cmd.writeTimestamp(vk::PipelineStageFlagBits::eBottomOfPipe, *pool_, index);
}

std::optional<double> GpuTimer::seconds(std::uint32_t a, std::uint32_t b) const {
    if (!supported_) return std::nullopt;
    std::uint64_t t[2];
    for (int k = 0; k < 2; ++k) {
        const auto [result, values] = pool_.getResults<std::uint64_t>((k == 0 ? a : b), 1, sizeof(std::uint64_t), sizeof(std::uint64_t),
                                                                      vk::QueryResultFlagBits::e64 | vk::QueryResultFlagBits::eWait);
        if (result != vk::Result::eSuccess) return std::nullopt;
        t[k] = values[0] & mask_;
    }
    return static_cast<double>(t[1] - t[0]) * period_ns_ * 1e-9;
}

}  // namespace vistf::gpu
