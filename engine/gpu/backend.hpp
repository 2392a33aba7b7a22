#pragma once
// Which API runs the kernels that have a CUDA twin (issue 37): Vulkan everywhere, or CUDA on
// an NVIDIA GPU in a build with VISTF_CUDA. Front ends parse the choice (--backend,
// VISTF_BACKEND), resolve it once here and pass the result in the methods' params
// (SomParams::backend); the methods report what ran. Plain C++: no Vulkan or CUDA header.
#include <string>

namespace vistf {

enum class Backend { automatic, vulkan, cuda };

/// "auto", "vulkan" or "cuda"; anything else throws InvalidParameter ("backend", exit 2).
Backend parse_backend(const std::string& name);
/// The name parse_backend reads.
const char* backend_name(Backend backend);

/// `option` as given (--backend), else VISTF_BACKEND, else automatic; a bad name is a
/// UsageError naming the option or the variable.
Backend requested_backend(const std::string& option);

/// Why CUDA cannot run here (a build without VISTF_CUDA, no NVIDIA GPU or driver, with the
/// CUDA runtime's own words), or empty when a CUDA device is there.
std::string cuda_unavailable_reason();

/// The backend that runs: cuda when asked for and available, else DeviceError (exit 4) saying
/// why; automatic takes Vulkan (see backend.cpp); vulkan stays.
Backend resolve_backend(Backend requested);

}  // namespace vistf
