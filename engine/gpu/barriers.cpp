#include "engine/gpu/barriers.hpp"

namespace vistf::gpu::barrier {

namespace {

void memory(vk::CommandBuffer cmd, vk::PipelineStageFlags src_stage, vk::AccessFlags src, vk::PipelineStageFlags dst_stage, vk::AccessFlags dst) {
    const vk::MemoryBarrier b{.srcAccessMask = src, .dstAccessMask = dst};
    cmd.pipelineBarrier(src_stage, dst_stage, {}, b, {}, {});
}

using Stage = vk::PipelineStageFlagBits;
using Access = vk::AccessFlagBits;

}  // namespace

void transfer_to_compute(vk::CommandBuffer cmd) {
    memory(cmd, Stage::eTransfer, Access::eTransferWrite, Stage::eComputeShader, Access::eShaderRead | Access::eShaderWrite);
}

void compute_to_compute(vk::CommandBuffer cmd) {
    memory(cmd, Stage::eComputeShader, Access::eShaderWrite, Stage::eComputeShader, Access::eShaderRead | Access::eShaderWrite);
}

void compute_to_host(vk::CommandBuffer cmd) { memory(cmd, Stage::eComputeShader, Access::eShaderWrite, Stage::eHost, Access::eHostRead); }

void compute_to_transfer(vk::CommandBuffer cmd) {
    memory(cmd, Stage::eComputeShader, Access::eShaderWrite, Stage::eTransfer, Access::eTransferRead);
}

void compute_to_transfer_write(vk::CommandBuffer cmd) {
    memory(cmd, Stage::eComputeShader, Access::eShaderWrite, Stage::eTransfer, Access::eTransferWrite);
}

void transfer_to_host(vk::CommandBuffer cmd) { memory(cmd, Stage::eTransfer, Access::eTransferWrite, Stage::eHost, Access::eHostRead); }

void clear_for_accumulation(vk::CommandBuffer cmd, vk::Buffer buffer) {
    cmd.fillBuffer(buffer, 0, VK_WHOLE_SIZE, 0);
    transfer_to_compute(cmd);
}

}  // namespace vistf::gpu::barrier
