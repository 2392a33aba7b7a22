#pragma once
// The headless Vulkan context: instance (with validation when asked), the chosen physical
// device, one compute queue and a command pool. It outlives every resource made from it.
//
// Device choice: a discrete GPU if present, else any other GPU, else a CPU device
// (lavapipe). `ContextOptions::device_name` (from --device or VISTF_DEVICE) picks by a
// case-insensitive substring of the device name instead.
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <vulkan/vulkan_raii.hpp>

namespace vistf::gpu {

namespace detail {
/// Validation messages collected by the debug-utils callback (thread-safe).
struct ValidationLog {
    std::mutex mutex;
    std::vector<std::string> list;
};
}  // namespace detail

struct ContextOptions {
    std::string device_name;  ///< substring of the device to use; empty: automatic
    bool validation = false;  ///< enable VK_LAYER_KHRONOS_validation and collect messages
    /// With validation: also its synchronization checks (missing barriers become messages).
    bool sync_validation = true;
    /// Run the discrete-GPU memory paths on any device: device data never lives in mapped
    /// memory, so every upload and readback of it takes the staging copies (VISTF_MEMORY=discrete).
    bool emulate_discrete_memory = false;
    /// Caps one allocation below the device's maxMemoryAllocationSize (0: the device's own);
    /// lets tests reach the allocation-limit paths without allocating gigabytes.
    std::uint64_t max_allocation_bytes = 0;
};

/// Fills unset fields from VISTF_DEVICE, VISTF_VALIDATION=1 and VISTF_MEMORY=discrete.
ContextOptions with_environment(ContextOptions options);

/// One physical device as seen by the survey: what it is, and whether we can use it.
struct DeviceCandidate {
    std::string name;
    std::string type;         ///< "discrete", "integrated", "virtual", "cpu", "other"
    std::string api_version;  ///< "1.3.230"
    std::string driver;
    std::uint64_t device_memory = 0;   ///< largest device-local heap (its budget where reported), bytes
    std::uint64_t max_allocation = 0;  ///< maxMemoryAllocationSize, bytes
    bool usable = false;
    std::string reason;       ///< why not usable, or why not chosen
    bool chosen = false;
};

/// Every device the loader reports, each with whether it is usable and which would be chosen.
std::vector<DeviceCandidate> survey_devices(const ContextOptions& options);

class Context {
public:
    /// Throws DeviceError listing each device and why it was rejected when none is usable.
    explicit Context(const ContextOptions& options);
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    const vk::raii::Device& device() const { return device_; }
    const vk::raii::PhysicalDevice& physical() const { return physical_; }
    vk::Queue queue() const { return *queue_; }
    std::uint32_t queue_family() const { return queue_family_; }
    const vk::PhysicalDeviceLimits& limits() const { return limits_; }
    const std::string& device_name() const { return device_name_; }
    bool validation_enabled() const { return messenger_ != nullptr; }
    /// False under VISTF_MEMORY=discrete: device-local data is then never mapped, even where
    /// its memory type is host-visible (lavapipe's only one is).
    bool maps_device_memory() const { return !emulate_discrete_; }
    /// A CPU implementation (lavapipe): work that is one long chain of dependent steps runs
    /// faster on the host there.
    bool is_cpu_device() const { return physical_.getProperties().deviceType == vk::PhysicalDeviceType::eCpu; }

    /// Validation messages (warnings and errors) received so far.
    std::vector<std::string> validation_messages() const;
    void clear_validation_messages();

    /// A memory type among `type_bits` that has all of `required`, preferring `preferred`.
    /// Throws DeviceError when none has the required properties.
    std::uint32_t memory_type(std::uint32_t type_bits, vk::MemoryPropertyFlags required,
                              vk::MemoryPropertyFlags preferred = {}) const;
    bool memory_type_has(std::uint32_t index, vk::MemoryPropertyFlags flags) const;
    /// Size of the largest device-local memory heap, in bytes.
    vk::DeviceSize largest_device_heap() const;
    /// What vistf may still allocate on that heap now: VK_EXT_memory_budget's heapBudget minus
    /// heapUsage where the driver offers it, else the heap's size.
    vk::DeviceSize device_memory_budget() const;
    /// The largest single allocation (maxMemoryAllocationSize, or ContextOptions' lower cap).
    vk::DeviceSize max_allocation() const { return max_allocation_; }
    /// Throws DeviceError naming `what` when `bytes` exceed max_allocation().
    void check_allocation(vk::DeviceSize bytes, const std::string& what) const;

    /// Records `record` into a fresh primary command buffer, submits it and waits on a fence.
    /// One-shot: use it for uploads, readbacks and single passes; work that is submitted again
    /// and again records a gpu::Sequence once instead. Thread-safe.
    void submit_and_wait(const std::function<void(vk::CommandBuffer)>& record) const;
    /// Submits to the queue (whose use Vulkan requires to be externally synchronised). Thread-safe.
    void submit(const vk::SubmitInfo& info, vk::Fence fence) const;

private:
    std::unique_ptr<detail::ValidationLog> messages_;  // stable address for the debug callback
    vk::raii::Context loader_;
    vk::raii::Instance instance_{nullptr};
    std::unique_ptr<vk::raii::DebugUtilsMessengerEXT> messenger_;
    vk::raii::PhysicalDevice physical_{nullptr};
    vk::raii::Device device_{nullptr};
    vk::raii::Queue queue_{nullptr};
    vk::raii::CommandPool pool_{nullptr};  // submit_and_wait's; guarded by mutex_
    mutable std::mutex mutex_;             // the queue and pool_
    std::uint32_t queue_family_ = 0;
    vk::PhysicalDeviceLimits limits_{};
    vk::PhysicalDeviceMemoryProperties memory_{};
    std::string device_name_;
    bool emulate_discrete_ = false;
    bool memory_budget_ext_ = false;
    vk::DeviceSize max_allocation_ = 0;
};

}  // namespace vistf::gpu
