#include "engine/gpu/buffer.hpp"

#include <cstring>

#include "engine/gpu/barriers.hpp"
#include "engine/io/payload.hpp"
#include "engine/util/errors.hpp"

namespace vistf::gpu {

Buffer::Buffer(const Context& ctx, vk::DeviceSize size, vk::BufferUsageFlags usage, MemoryUse use) : ctx_(&ctx), size_(size) {
    if (size == 0) throw DeviceError("cannot create an empty buffer");
    if ((usage & vk::BufferUsageFlagBits::eStorageBuffer) && size > ctx.limits().maxStorageBufferRange)
        throw DeviceError(ctx.device_name() + ": a storage buffer of " + io::format_bytes(static_cast<double>(size)) +
                          " exceeds the device's maxStorageBufferRange of " +
                          io::format_bytes(static_cast<double>(ctx.limits().maxStorageBufferRange)) + "; split the data");
    // Every buffer may be cleared (vkCmdFillBuffer) or reached by staging copies.
    usage |= vk::BufferUsageFlagBits::eTransferDst | vk::BufferUsageFlagBits::eTransferSrc;
    buffer_ = vk::raii::Buffer(ctx.device(), vk::BufferCreateInfo{.size = size, .usage = usage, .sharingMode = vk::SharingMode::eExclusive});
    const auto req = buffer_.getMemoryRequirements();
    ctx.check_allocation(req.size, "a buffer");
    using M = vk::MemoryPropertyFlagBits;
    std::uint32_t type = 0;
    switch (use) {
        case MemoryUse::device: type = ctx.memory_type(req.memoryTypeBits, M::eDeviceLocal); break;
        case MemoryUse::upload: type = ctx.memory_type(req.memoryTypeBits, M::eHostVisible | M::eHostCoherent); break;
        case MemoryUse::readback: type = ctx.memory_type(req.memoryTypeBits, M::eHostVisible, M::eHostCached | M::eHostCoherent); break;
    }
    try {
        memory_ = vk::raii::DeviceMemory(ctx.device(), vk::MemoryAllocateInfo{.allocationSize = req.size, .memoryTypeIndex = type});
    } catch (const vk::SystemError& e) {
        throw DeviceError(ctx.device_name() + ": cannot allocate " + io::format_bytes(static_cast<double>(req.size)) + " (" + e.what() + ")");
    }
    buffer_.bindMemory(*memory_, 0);
    // Device data under VISTF_MEMORY=discrete stays unmapped: staging, as on a discrete GPU.
    if (ctx.memory_type_has(type, M::eHostVisible) && (use != MemoryUse::device || ctx.maps_device_memory())) {
        mapped_ = static_cast<std::byte*>(memory_.mapMemory(0, VK_WHOLE_SIZE));
        coherent_ = ctx.memory_type_has(type, M::eHostCoherent);
    }
}

void Buffer::upload(std::span<const std::byte> bytes, vk::DeviceSize offset) {
    if (offset + bytes.size() > size_) throw std::out_of_range("Buffer::upload past the end");
    if (bytes.empty()) return;
    if (mapped_) {
        std::memcpy(mapped_ + offset, bytes.data(), bytes.size());
        if (!coherent_) memory_.getDevice().flushMappedMemoryRanges(vk::MappedMemoryRange{.memory = *memory_, .offset = 0, .size = VK_WHOLE_SIZE});
        return;
    }
    Buffer staging(*ctx_, bytes.size(), vk::BufferUsageFlagBits::eTransferSrc, MemoryUse::upload);
    staging.upload(bytes);
    ctx_->submit_and_wait([&](vk::CommandBuffer cmd) {
        barrier::compute_to_transfer_write(cmd);  // earlier shaders are done with the old contents
        cmd.copyBuffer(staging.handle(), *buffer_, vk::BufferCopy{.srcOffset = 0, .dstOffset = offset, .size = bytes.size()});
        barrier::transfer_to_compute(cmd);  // later shaders see the new contents
    });
}

std::span<const std::byte> Buffer::read_in_place() const {
    if (!mapped_) return {};
    if (!coherent_) memory_.getDevice().invalidateMappedMemoryRanges(vk::MappedMemoryRange{.memory = *memory_, .offset = 0, .size = VK_WHOLE_SIZE});
    return {mapped_, static_cast<std::size_t>(size_)};
}

void Buffer::download(std::span<std::byte> out, vk::DeviceSize offset) const {
    if (offset + out.size() > size_) throw std::out_of_range("Buffer::download past the end");
    if (out.empty()) return;
    if (const auto in_place = read_in_place(); !in_place.empty()) {
        std::memcpy(out.data(), in_place.data() + offset, out.size());
        return;
    }
    Buffer staging(*ctx_, out.size(), vk::BufferUsageFlagBits::eTransferDst, MemoryUse::readback);
    ctx_->submit_and_wait([&](vk::CommandBuffer cmd) {
        barrier::compute_to_transfer(cmd);  // shader writes land before the copy reads them
        cmd.copyBuffer(*buffer_, staging.handle(), vk::BufferCopy{.srcOffset = offset, .dstOffset = 0, .size = out.size()});
        barrier::transfer_to_host(cmd);  // the host reads the staging buffer after the fence
    });
    staging.download(out);
}

}  // namespace vistf::gpu
