#include "engine/gpu/context.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "engine/io/payload.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"

namespace vistf::gpu {

namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";
constexpr std::uint32_t kApiVersion = VK_API_VERSION_1_2;

std::string version_text(std::uint32_t v) {
    return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
           std::to_string(VK_API_VERSION_PATCH(v));
}

// driverVersion is vendor-defined: NVIDIA packs 10.8.8.6 bits, Intel's Windows driver 18.14,
// most others (Mesa included) use the Vulkan version encoding.
std::string driver_version_text(std::uint32_t vendor, std::uint32_t v) {
    if (vendor == 0x10de)
        return std::to_string(v >> 22) + "." + std::to_string((v >> 14) & 0xff) + "." + std::to_string((v >> 6) & 0xff) + "." + std::to_string(v & 0x3f);
#ifdef _WIN32
    if (vendor == 0x8086) return std::to_string(v >> 14) + "." + std::to_string(v & 0x3fff);
#endif
    return version_text(v);
}

std::string type_text(vk::PhysicalDeviceType t) {
    switch (t) {
        case vk::PhysicalDeviceType::eDiscreteGpu: return "discrete";
        case vk::PhysicalDeviceType::eIntegratedGpu: return "integrated";
        case vk::PhysicalDeviceType::eVirtualGpu: return "virtual";
        case vk::PhysicalDeviceType::eCpu: return "cpu";
        default: return "other";
    }
}

int preference(vk::PhysicalDeviceType t) {
    switch (t) {
        case vk::PhysicalDeviceType::eDiscreteGpu: return 4;
        case vk::PhysicalDeviceType::eIntegratedGpu: return 3;
        case vk::PhysicalDeviceType::eVirtualGpu: return 2;
        case vk::PhysicalDeviceType::eCpu: return 1;
        default: return 0;
    }
}

std::optional<std::uint32_t> compute_family(const vk::raii::PhysicalDevice& pd) {
    const auto families = pd.getQueueFamilyProperties();
    // Prefer a family with graphics too: the viewer renders on the same queue.
    for (int pass = 0; pass < 2; ++pass)
        for (std::uint32_t i = 0; i < families.size(); ++i) {
            const auto f = families[i].queueFlags;
            if ((f & vk::QueueFlagBits::eCompute) && (pass == 1 || (f & vk::QueueFlagBits::eGraphics))) return i;
        }
    return std::nullopt;
}

// The least memory a useful run needs: one 128 MiB storage buffer (lavapipe's limit, what the
// run pools and views are sized for) in a heap that also holds a 256^3 volume's images.
constexpr vk::DeviceSize kMinAllocation = vk::DeviceSize{128} << 20, kMinDeviceMemory = vk::DeviceSize{512} << 20;

vk::DeviceSize max_allocation_size(const vk::raii::PhysicalDevice& pd) {
    const auto chain = pd.getProperties2<vk::PhysicalDeviceProperties2, vk::PhysicalDeviceMaintenance3Properties>();
    return chain.get<vk::PhysicalDeviceMaintenance3Properties>().maxMemoryAllocationSize;
}

bool has_extension(const vk::raii::PhysicalDevice& pd, const char* name) {
    const auto exts = pd.enumerateDeviceExtensionProperties();
    return std::any_of(exts.begin(), exts.end(), [&](const vk::ExtensionProperties& e) { return std::string(e.extensionName.data()) == name; });
}

vk::DeviceSize largest_local_heap(const vk::PhysicalDeviceMemoryProperties& heaps) {
    vk::DeviceSize best = 0;
    for (std::uint32_t i = 0; i < heaps.memoryHeapCount; ++i)
        if (heaps.memoryHeaps[i].flags & vk::MemoryHeapFlagBits::eDeviceLocal) best = std::max(best, heaps.memoryHeaps[i].size);
    return best;
}

// The largest device-local heap, and what is left of its budget where the driver reports one.
vk::DeviceSize device_memory(const vk::raii::PhysicalDevice& pd, bool budget_ext) {
    if (budget_ext) {
        vk::DeviceSize best = 0;
        const auto chain = pd.getMemoryProperties2<vk::PhysicalDeviceMemoryProperties2, vk::PhysicalDeviceMemoryBudgetPropertiesEXT>();
        const auto& heaps = chain.get<vk::PhysicalDeviceMemoryProperties2>().memoryProperties;
        const auto& budget = chain.get<vk::PhysicalDeviceMemoryBudgetPropertiesEXT>();
        for (std::uint32_t i = 0; i < heaps.memoryHeapCount; ++i)
            if (heaps.memoryHeaps[i].flags & vk::MemoryHeapFlagBits::eDeviceLocal)
                best = std::max(best, budget.heapBudget[i] > budget.heapUsage[i] ? budget.heapBudget[i] - budget.heapUsage[i] : 0);
        return best;
    }
    return largest_local_heap(pd.getMemoryProperties());
}

// Empty string when usable, else the reason.
std::string rejection(const vk::raii::PhysicalDevice& pd) {
    const auto props = pd.getProperties();
    if (props.apiVersion < kApiVersion) return "Vulkan " + version_text(props.apiVersion) + " < 1.2 required";
    if (!compute_family(pd)) return "no compute queue";
    // The integer formats of the volume images (gpu_volume.cpp) and the R32_SFLOAT opacity
    // multiplier, all fetched with texelFetch: no filtering, the shaders interpolate themselves.
    const auto sampled = vk::FormatFeatureFlagBits::eSampledImage | vk::FormatFeatureFlagBits::eTransferDst;
    const std::pair<vk::Format, const char*> formats[] = {
        {vk::Format::eR8Uint, "R8_UINT"},         {vk::Format::eR16Uint, "R16_UINT"},           {vk::Format::eR8G8Uint, "R8G8_UINT"},
        {vk::Format::eR16G16Uint, "R16G16_UINT"}, {vk::Format::eR8G8B8A8Uint, "R8G8B8A8_UINT"}, {vk::Format::eR16G16B16A16Uint, "R16G16B16A16_UINT"},
        {vk::Format::eR32Sfloat, "R32_SFLOAT"}};
    for (const auto& [f, name] : formats)
        if ((pd.getFormatProperties(f).optimalTilingFeatures & sampled) != sampled) return std::string("cannot sample ") + name + " 3-D images";
    if (props.limits.maxComputeWorkGroupInvocations < 256) return "fewer than 256 compute invocations per workgroup";
    if (const vk::DeviceSize largest = max_allocation_size(pd); largest < kMinAllocation)
        return "allocations are limited to " + io::format_bytes(static_cast<double>(largest)) + " (maxMemoryAllocationSize; 128 MiB needed)";
    const vk::DeviceSize memory = device_memory(pd, has_extension(pd, VK_EXT_MEMORY_BUDGET_EXTENSION_NAME));
    if (memory < kMinDeviceMemory) return "only " + io::format_bytes(static_cast<double>(memory)) + " of device memory available (512 MiB needed)";
    return "";
}

bool name_matches(const std::string& device, const std::string& wanted) {
    return wanted.empty() || text::lower(device).find(text::lower(wanted)) != std::string::npos;
}

vk::raii::Instance make_instance(const vk::raii::Context& loader, bool validation, bool sync_validation = false) {
    vk::ApplicationInfo app{.pApplicationName = "vistf", .applicationVersion = 1, .pEngineName = "vistf", .engineVersion = 1,
                            .apiVersion = kApiVersion};
    std::vector<const char*> layers, extensions;
    if (validation) {
        const auto available = loader.enumerateInstanceLayerProperties();
        const bool found = std::any_of(available.begin(), available.end(),
                                       [](const vk::LayerProperties& l) { return std::string(l.layerName.data()) == kValidationLayer; });
        if (!found)
            throw DeviceError(std::string("validation was requested but ") + kValidationLayer +
                              " is not installed (apt-get install vulkan-validationlayers)");
        layers.push_back(kValidationLayer);
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
        if (sync_validation) extensions.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);  // provided by the layer
    }
    const vk::ValidationFeatureEnableEXT enables[] = {vk::ValidationFeatureEnableEXT::eSynchronizationValidation};
    const vk::ValidationFeaturesEXT features{.enabledValidationFeatureCount = 1, .pEnabledValidationFeatures = enables};
    vk::InstanceCreateInfo info{.pNext = validation && sync_validation ? &features : nullptr,
                                .pApplicationInfo = &app,
                                .enabledLayerCount = static_cast<std::uint32_t>(layers.size()),
                                .ppEnabledLayerNames = layers.data(),
                                .enabledExtensionCount = static_cast<std::uint32_t>(extensions.size()),
                                .ppEnabledExtensionNames = extensions.data()};
    try {
        return vk::raii::Instance(loader, info);
    } catch (const vk::SystemError& e) {
        throw DeviceError(std::string("cannot create a Vulkan instance (") + e.what() +
                          "); is a Vulkan driver installed? (apt-get install mesa-vulkan-drivers)");
    }
}

struct Survey {
    std::vector<DeviceCandidate> candidates;
    int chosen = -1;
};

Survey survey(const vk::raii::Instance& instance, const ContextOptions& options) {
    Survey s;
    vk::raii::PhysicalDevices devices(instance);
    int best_pref = -1;
    for (std::size_t i = 0; i < devices.size(); ++i) {
        const auto props = devices[i].getProperties();
        DeviceCandidate c;
        c.name = props.deviceName.data();
        c.type = type_text(props.deviceType);
        c.api_version = version_text(props.apiVersion);
        c.driver = driver_version_text(props.vendorID, props.driverVersion);
        c.device_memory = device_memory(devices[i], has_extension(devices[i], VK_EXT_MEMORY_BUDGET_EXTENSION_NAME));
        c.max_allocation = max_allocation_size(devices[i]);
        c.reason = rejection(devices[i]);
        c.usable = c.reason.empty();
        if (c.usable && !name_matches(c.name, options.device_name))
            c.reason = "not selected: name does not contain \"" + options.device_name + "\" (--device / VISTF_DEVICE)";
        else if (c.usable && preference(props.deviceType) > best_pref) {
            best_pref = preference(props.deviceType);
            s.chosen = static_cast<int>(i);
        }
        s.candidates.push_back(c);
    }
    for (std::size_t i = 0; i < s.candidates.size(); ++i) {
        auto& c = s.candidates[i];
        if (static_cast<int>(i) == s.chosen) {
            c.chosen = true;
            c.reason = options.device_name.empty() ? "chosen (most preferred type: discrete > integrated > virtual > cpu)"
                                                   : "chosen (matches \"" + options.device_name + "\")";
        } else if (c.usable && c.reason.empty()) {
            c.reason = "usable, but a more preferred device was chosen";
        }
    }
    return s;
}

VKAPI_ATTR VkBool32 VKAPI_CALL on_debug_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT,
                                                const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    auto* log = static_cast<detail::ValidationLog*>(user);
    const std::string msg = std::string(severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT ? "error: " : "warning: ") +
                            (data && data->pMessage ? data->pMessage : "(no message)");
    std::fprintf(stderr, "vulkan validation %s\n", msg.c_str());
    std::lock_guard lock(log->mutex);
    log->list.push_back(msg);
    return VK_FALSE;
}

}  // namespace

ContextOptions with_environment(ContextOptions options) {
    if (options.device_name.empty())
        if (const char* d = std::getenv("VISTF_DEVICE")) options.device_name = d;
    if (const char* v = std::getenv("VISTF_VALIDATION"); v && std::string(v) == "1") options.validation = true;
    if (const char* m = std::getenv("VISTF_MEMORY")) {
        const std::string mode = m;
        if (mode == "discrete") options.emulate_discrete_memory = true;
        else if (!mode.empty() && mode != "auto") throw UsageError("VISTF_MEMORY must be auto or discrete, got \"" + mode + "\"");
    }
    return options;
}

std::vector<DeviceCandidate> survey_devices(const ContextOptions& options) {
    vk::raii::Context loader;
    const vk::raii::Instance instance = make_instance(loader, false);
    return survey(instance, options).candidates;
}

Context::Context(const ContextOptions& options) : messages_(std::make_unique<detail::ValidationLog>()) {
    instance_ = make_instance(loader_, options.validation, options.sync_validation);
    emulate_discrete_ = options.emulate_discrete_memory;
    if (options.validation) {
        // The callback's user pointer must outlive the messenger: messages_ is on the heap
        // and, declared first, destroyed last.
        vk::DebugUtilsMessengerCreateInfoEXT info{
            .messageSeverity = vk::DebugUtilsMessageSeverityFlagBitsEXT::eWarning | vk::DebugUtilsMessageSeverityFlagBitsEXT::eError,
            .messageType = vk::DebugUtilsMessageTypeFlagBitsEXT::eGeneral | vk::DebugUtilsMessageTypeFlagBitsEXT::eValidation,
            .pfnUserCallback = &on_debug_message,
            .pUserData = messages_.get()};
        messenger_ = std::make_unique<vk::raii::DebugUtilsMessengerEXT>(instance_, info);
    }
    const Survey s = survey(instance_, options);
    if (s.chosen < 0) {
        std::string why = "no usable Vulkan device";
        if (!options.device_name.empty()) why += " matching \"" + options.device_name + "\"";
        if (s.candidates.empty()) why += ": the loader found no devices (is mesa-vulkan-drivers installed?)";
        for (const auto& c : s.candidates) why += "\n  " + c.name + " (" + c.type + "): " + c.reason;
        throw DeviceError(why);
    }
    vk::raii::PhysicalDevices devices(instance_);
    physical_ = std::move(devices[static_cast<std::size_t>(s.chosen)]);
    const auto props = physical_.getProperties();
    limits_ = props.limits;
    memory_ = physical_.getMemoryProperties();
    device_name_ = props.deviceName.data();
    queue_family_ = *compute_family(physical_);
    max_allocation_ = max_allocation_size(physical_);
    if (options.max_allocation_bytes) max_allocation_ = std::min<vk::DeviceSize>(max_allocation_, options.max_allocation_bytes);
    memory_budget_ext_ = has_extension(physical_, VK_EXT_MEMORY_BUDGET_EXTENSION_NAME);

    const float priority = 1.0f;
    vk::DeviceQueueCreateInfo queue_info{.queueFamilyIndex = queue_family_, .queueCount = 1, .pQueuePriorities = &priority};
    const char* budget_ext = VK_EXT_MEMORY_BUDGET_EXTENSION_NAME;
    vk::DeviceCreateInfo device_info{.queueCreateInfoCount = 1, .pQueueCreateInfos = &queue_info,
                                     .enabledExtensionCount = memory_budget_ext_ ? 1u : 0u, .ppEnabledExtensionNames = &budget_ext};
    device_ = vk::raii::Device(physical_, device_info);
    queue_ = vk::raii::Queue(device_, queue_family_, 0);
    pool_ = vk::raii::CommandPool(device_, vk::CommandPoolCreateInfo{.flags = vk::CommandPoolCreateFlagBits::eTransient,
                                                                      .queueFamilyIndex = queue_family_});
}

Context::~Context() = default;

std::vector<std::string> Context::validation_messages() const {
    std::lock_guard lock(messages_->mutex);
    return messages_->list;
}

void Context::clear_validation_messages() {
    std::lock_guard lock(messages_->mutex);
    messages_->list.clear();
}

bool Context::memory_type_has(std::uint32_t index, vk::MemoryPropertyFlags flags) const {
    return (memory_.memoryTypes[index].propertyFlags & flags) == flags;
}

std::uint32_t Context::memory_type(std::uint32_t type_bits, vk::MemoryPropertyFlags required, vk::MemoryPropertyFlags preferred) const {
    std::optional<std::uint32_t> fallback;
    for (std::uint32_t i = 0; i < memory_.memoryTypeCount; ++i) {
        if (!(type_bits & (1u << i)) || !memory_type_has(i, required)) continue;
        if (memory_type_has(i, preferred)) return i;
        if (!fallback) fallback = i;
    }
    if (fallback) return *fallback;
    throw DeviceError(device_name_ + ": no memory type with the required properties " + vk::to_string(required));
}

vk::DeviceSize Context::largest_device_heap() const { return largest_local_heap(memory_); }

vk::DeviceSize Context::device_memory_budget() const { return device_memory(physical_, memory_budget_ext_); }

void Context::check_allocation(vk::DeviceSize bytes, const std::string& what) const {
    if (bytes > max_allocation_)
        throw DeviceError(device_name_ + ": " + what + " needs one allocation of " + io::format_bytes(static_cast<double>(bytes)) +
                          ", more than the device's maxMemoryAllocationSize of " + io::format_bytes(static_cast<double>(max_allocation_)));
}

void Context::submit(const vk::SubmitInfo& info, vk::Fence fence) const {
    const std::lock_guard lock(mutex_);
    queue_.submit(info, fence);
}

void Context::submit_and_wait(const std::function<void(vk::CommandBuffer)>& record) const {
    const std::lock_guard lock(mutex_);  // held until the command buffer is freed to pool_
    vk::raii::CommandBuffers cmds(device_, vk::CommandBufferAllocateInfo{.commandPool = *pool_, .level = vk::CommandBufferLevel::ePrimary,
                                                                         .commandBufferCount = 1});
    vk::CommandBuffer cmd = *cmds[0];
    cmd.begin(vk::CommandBufferBeginInfo{.flags = vk::CommandBufferUsageFlagBits::eOneTimeSubmit});
    record(cmd);
    cmd.end();
    const vk::raii::Fence fence(device_, vk::FenceCreateInfo{});
    queue_.submit(vk::SubmitInfo{.commandBufferCount = 1, .pCommandBuffers = &cmd}, *fence);  // under the lock already
    // Wait without a timeout: a slow software device may take many seconds for big batches.
    if (device_.waitForFences({*fence}, VK_TRUE, UINT64_MAX) != vk::Result::eSuccess)
        throw DeviceError(device_name_ + ": waiting for the GPU failed");
}

}  // namespace vistf::gpu
