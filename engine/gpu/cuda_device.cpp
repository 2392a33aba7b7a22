#include "engine/gpu/cuda_device.hpp"

#include <cstring>
#include <string>

#include <cuda_runtime_api.h>

#include "engine/util/errors.hpp"

namespace vistf::gpu {

int use_cuda_device_of(const Context& ctx) {
    // Vulkan 1.1's ID properties: the context's instance asks for 1.2.
    const auto chain = ctx.physical().getProperties2<vk::PhysicalDeviceProperties2, vk::PhysicalDeviceIDProperties>();
    const auto& uuid = chain.get<vk::PhysicalDeviceIDProperties>().deviceUUID;
    int count = 0;
    if (cudaGetDeviceCount(&count) != cudaSuccess) return -1;
    for (int d = 0; d < count; ++d) {
        cudaDeviceProp prop{};
        if (cudaGetDeviceProperties(&prop, d) != cudaSuccess) continue;
        static_assert(sizeof prop.uuid.bytes == VK_UUID_SIZE);
        if (std::memcmp(prop.uuid.bytes, uuid.data(), VK_UUID_SIZE) != 0) continue;
        if (const cudaError_t status = cudaSetDevice(d); status != cudaSuccess)
            throw DeviceError(std::string("CUDA: cudaSetDevice: ") + cudaGetErrorString(status));
        return d;
    }
    return -1;
}

}  // namespace vistf::gpu
