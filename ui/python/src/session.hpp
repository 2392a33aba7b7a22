#pragma once
// The one Vulkan context of the Python process: created on first use (VISTF_DEVICE and
// VISTF_VALIDATION as the CLI reads them, or vistf.use_device) and reused by every call, from
// any thread (gpu::Context's submissions are thread-safe).
#include <string>

#include "engine/gpu/context.hpp"

namespace vistf::python {

/// The process's context, created on the first call. Throws DeviceError when no device is usable.
const gpu::Context& context();
/// Chooses the device by name (a substring, as --device) before the context exists; after,
/// only the name of the device already in use is accepted (ValueError otherwise).
void use_device(const std::string& name);
/// The name of the device in use, creating the context if need be.
std::string device_name();

}  // namespace vistf::python
