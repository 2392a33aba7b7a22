#pragma once
// A Vulkan buffer with its own memory allocation (we need few, large allocations).
// Host-visible buffers stay mapped; device-local ones are filled and read through a
// staging buffer, so callers never care which kind the device gave them.
#include <span>

#include "engine/gpu/context.hpp"

namespace vistf::gpu {

enum class MemoryUse {
    device,    ///< fastest for the GPU; host access goes through staging copies
    upload,    ///< host-visible, written by the CPU
    readback,  ///< host-visible, read by the CPU (cached when the device offers it)
};

class Buffer {
public:
    /// Throws DeviceError when `size` exceeds maxStorageBufferRange for a storage buffer, or
    /// the device is out of memory; the message gives the size and the limit.
    Buffer(const Context& ctx, vk::DeviceSize size, vk::BufferUsageFlags usage, MemoryUse use);

    vk::Buffer handle() const { return *buffer_; }
    vk::DeviceSize size() const { return size_; }
    /// Mapped pointer for host-visible memory, nullptr otherwise.
    std::byte* mapped() const { return mapped_; }

    /// Copies `bytes` into the buffer at `offset` (directly or via staging), waiting for completion.
    void upload(std::span<const std::byte> bytes, vk::DeviceSize offset = 0);
    /// Copies from the buffer at `offset` into `out`, waiting for completion.
    void download(std::span<std::byte> out, vk::DeviceSize offset = 0) const;

    /// The buffer's memory as the host sees it after the device's writes (invalidated where it
    /// is not coherent), to read large results in place; empty where the host does not map it.
    std::span<const std::byte> read_in_place() const;

    template <class T>
    void upload_span(std::span<const T> values) { upload(std::as_bytes(values)); }
    template <class T>
    std::vector<T> download_vector(std::size_t count) const {
        std::vector<T> v(count);
        download(std::as_writable_bytes(std::span(v)));
        return v;
    }

private:
    const Context* ctx_;
    vk::raii::Buffer buffer_{nullptr};
    vk::raii::DeviceMemory memory_{nullptr};
    vk::DeviceSize size_ = 0;
    std::byte* mapped_ = nullptr;
    bool coherent_ = true;
};

}  // namespace vistf::gpu
