#pragma once
// Which CUDA device is a Vulkan context's GPU (issue 37): the one whose UUID
// (cudaDeviceProp::uuid) is the context's VkPhysicalDeviceIDProperties::deviceUUID, so that
// the CUDA kernels work beside Vulkan on one GPU. Built only with VISTF_CUDA (cuda_device.cpp);
// its callers are the CUDA paths in compute/.
#include "engine/gpu/context.hpp"

namespace vistf::gpu {

/// Makes the CUDA device of `ctx`'s GPU current and returns its CUDA ordinal; -1, and CUDA's
/// current device unchanged, when none matches (a Vulkan device of another vendor, lavapipe).
int use_cuda_device_of(const Context& ctx);

}  // namespace vistf::gpu
