#pragma once
// The few memory dependencies vistf's submissions need, each named for what it orders (after
// Sascha Willems' computeheadless, which says at every barrier why it is there). Global
// memory barriers: every buffer of a pass is covered, and the passes are small in number.
#include <vulkan/vulkan.hpp>

namespace vistf::gpu::barrier {

/// A clear or copy (fillBuffer, copyBuffer) lands before compute shaders read or add to it.
void transfer_to_compute(vk::CommandBuffer cmd);
/// One dispatch's writes are seen by the next dispatch.
void compute_to_compute(vk::CommandBuffer cmd);
/// Shader writes are seen by the host once the submission's fence has signalled.
void compute_to_host(vk::CommandBuffer cmd);
/// Shader writes are complete before a copy reads them (to a readback buffer).
void compute_to_transfer(vk::CommandBuffer cmd);
/// Earlier shaders are done with a resource (reads and writes) before a copy overwrites it.
void compute_to_transfer_write(vk::CommandBuffer cmd);
/// A copy's writes are seen by the host once the fence has signalled.
void transfer_to_host(vk::CommandBuffer cmd);

/// The common pass: clear `buffer` to zero so that shaders can accumulate into it.
void clear_for_accumulation(vk::CommandBuffer cmd, vk::Buffer buffer);

}  // namespace vistf::gpu::barrier
