#include "ui/python/src/session.hpp"

#include <mutex>

#include "engine/util/errors.hpp"

namespace vistf::python {

namespace {

std::mutex mutex;                  // guards the two below
// Never destroyed: at exit a daemon thread (or a Dask worker's) may still be inside a call, and
// the Vulkan loader's own teardown order is not ours to rely on. The OS reclaims it.
gpu::Context* instance = nullptr;
std::string chosen_device;

}  // namespace

const gpu::Context& context() {
    const std::lock_guard lock(mutex);
    if (!instance) {
        gpu::ContextOptions options = gpu::with_environment({});
        if (!chosen_device.empty()) options.device_name = chosen_device;
        instance = new gpu::Context(options);
    }
    return *instance;
}

void use_device(const std::string& name) {
    const std::lock_guard lock(mutex);
    if (instance) {
        if (instance->device_name().find(name) != std::string::npos) return;
        throw UsageError("device: the process already uses \"" + instance->device_name() + "\"; vistf.use_device(\"" + name +
                         "\") must come before the first call that uses the device");
    }
    chosen_device = name;
}

std::string device_name() { return context().device_name(); }

}  // namespace vistf::python
