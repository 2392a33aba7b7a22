#include "engine/gpu/backend.hpp"

#include <cstdlib>

#include "engine/util/errors.hpp"

#if VISTF_HAS_CUDA
#include <cuda_runtime_api.h>
#endif

namespace vistf {

Backend parse_backend(const std::string& name) {
    if (name == "auto") return Backend::automatic;
    if (name == "vulkan") return Backend::vulkan;
    if (name == "cuda") return Backend::cuda;
    throw InvalidParameter("backend", "\"" + name + "\"", "vulkan, cuda, auto");
}

const char* backend_name(Backend backend) {
    switch (backend) {
        case Backend::vulkan: return "vulkan";
        case Backend::cuda: return "cuda";
        case Backend::automatic: break;
    }
    return "auto";
}

Backend requested_backend(const std::string& option) {
    if (!option.empty()) return parse_backend(option);
    if (const char* env = std::getenv("VISTF_BACKEND"); env && *env) {
        try {
            return parse_backend(env);
        } catch (const InvalidParameter&) {  // the environment's, not an option's
            throw UsageError(std::string("VISTF_BACKEND must be vulkan, cuda or auto, got \"") + env + "\"");
        }
    }
    return Backend::automatic;
}

std::string cuda_unavailable_reason() {
#if VISTF_HAS_CUDA
    int count = 0;
    // Without a driver (no NVIDIA GPU) this is cudaErrorInsufficientDriver; with one but no
    // GPU, cudaErrorNoDevice.
    if (const cudaError_t status = cudaGetDeviceCount(&count); status == cudaErrorInsufficientDriver)
        return std::string("no NVIDIA GPU with a driver for this CUDA runtime (none, or an older driver; cudaGetDeviceCount: ") +
               cudaGetErrorString(status) + ")";
    else if (status != cudaSuccess)
        return std::string("no NVIDIA GPU for CUDA (cudaGetDeviceCount: ") + cudaGetErrorString(status) + ")";
    if (count == 0) return "no NVIDIA GPU for CUDA (cudaGetDeviceCount found 0 devices)";
    return {};
#else
    return "this vistf was built without CUDA (configure with -DVISTF_CUDA=ON and a CUDA toolkit)";
#endif
}

Backend resolve_backend(Backend requested) {
    if (requested == Backend::cuda) {
        if (const std::string why = cuda_unavailable_reason(); !why.empty()) throw DeviceError("backend cuda: " + why);
        return Backend::cuda;
    }
    // auto: Vulkan until bench/device_check.sh cuda has shown the CUDA kernels faster on a lent
    // NVIDIA GPU; they have been built and host-tested, not yet run on one.
    return Backend::vulkan;
}

}  // namespace vistf
