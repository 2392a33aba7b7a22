#include "engine/gpu/sequence.hpp"

#include <stdexcept>

#include "engine/util/errors.hpp"

namespace vistf::gpu {

Sequence::Sequence(const Context& ctx, std::uint32_t timestamps)
    : ctx_(ctx),
      pool_(ctx.device(), vk::CommandPoolCreateInfo{.flags = vk::CommandPoolCreateFlagBits::eResetCommandBuffer, .queueFamilyIndex = ctx.queue_family()}),
      fence_(ctx.device(), vk::FenceCreateInfo{}) {
    vk::raii::CommandBuffers cmds(ctx.device(), vk::CommandBufferAllocateInfo{.commandPool = *pool_, .level = vk::CommandBufferLevel::ePrimary,
                                                                              .commandBufferCount = 1});
    cmd_ = std::move(cmds[0]);
    if (timestamps) timer_.emplace(ctx, timestamps);
}

Sequence::~Sequence() {
    // Resources a submission uses must outlive it: never destroy the pool under running work.
    if (in_flight_) (void)ctx_.device().waitForFences({*fence_}, VK_TRUE, UINT64_MAX);
}

void Sequence::record(const std::function<void(vk::CommandBuffer)>& record) {
    if (in_flight_) throw std::logic_error("Sequence::record while a submission is in flight");
    cmd_.reset();
    cmd_.begin(vk::CommandBufferBeginInfo{});  // not one-time: it is submitted again
    if (timer_) timer_->reset(*cmd_);
    record(*cmd_);
    cmd_.end();
    recorded_ = true;
}

void Sequence::submit() {
    if (!recorded_) throw std::logic_error("Sequence::submit before record");
    if (in_flight_) throw std::logic_error("Sequence::submit before the last submission was awaited");
    ctx_.device().resetFences({*fence_});
    const vk::CommandBuffer cmd = *cmd_;
    ctx_.submit(vk::SubmitInfo{.commandBufferCount = 1, .pCommandBuffers = &cmd}, *fence_);
    in_flight_ = true;
    ++submissions_;
}

void Sequence::await() {
    if (!in_flight_) return;
    in_flight_ = false;
    // No timeout: a slow software device may take many seconds for a large batch.
    if (ctx_.device().waitForFences({*fence_}, VK_TRUE, UINT64_MAX) != vk::Result::eSuccess)
        throw DeviceError(ctx_.device_name() + ": waiting for the GPU failed");
}

void Sequence::mark(vk::CommandBuffer cmd, std::uint32_t index) const {
    if (timer_) timer_->mark(cmd, index);
}

std::optional<double> Sequence::seconds(std::uint32_t a, std::uint32_t b) const {
    if (!timer_ || in_flight_) return std::nullopt;
    return timer_->seconds(a, b);
}

}  // namespace vistf::gpu
