#include "engine/gpu/image3d.hpp"

#include <algorithm>

#include "engine/gpu/barriers.hpp"
#include "engine/gpu/buffer.hpp"
#include "engine/io/payload.hpp"
#include "engine/util/errors.hpp"

namespace vistf::gpu {

namespace {

vk::ImageSubresourceRange whole() {
    return {.aspectMask = vk::ImageAspectFlagBits::eColor, .baseMipLevel = 0, .levelCount = 1, .baseArrayLayer = 0, .layerCount = 1};
}

}  // namespace

std::size_t texel_size(vk::Format format) {
    switch (format) {
        case vk::Format::eR8Unorm: case vk::Format::eR8Uint: return 1;
        case vk::Format::eR16Unorm: case vk::Format::eR16Uint: case vk::Format::eR16Sfloat: case vk::Format::eR8G8Uint: return 2;
        case vk::Format::eR32Sfloat: case vk::Format::eR32Uint: case vk::Format::eR8G8B8A8Unorm: case vk::Format::eR8G8B8A8Uint: case vk::Format::eR16G16Uint: return 4;
        case vk::Format::eR16G16B16A16Sfloat: case vk::Format::eR16G16B16A16Uint: return 8;
        case vk::Format::eR32G32B32A32Sfloat: return 16;
        default: throw std::invalid_argument("texel_size: unsupported format " + vk::to_string(format));
    }
}

Image3D::Image3D(const Context& ctx, std::array<std::uint32_t, 3> extent, vk::Format format, vk::ImageUsageFlags usage)
    : ctx_(&ctx), format_(format), extent_(extent) {
    const std::uint32_t max_dim = ctx.limits().maxImageDimension3D;
    for (int a = 0; a < 3; ++a)
        if (extent[a] == 0 || extent[a] > max_dim)
            throw DeviceError(ctx.device_name() + ": a " + std::to_string(extent[0]) + " x " + std::to_string(extent[1]) + " x " +
                              std::to_string(extent[2]) + " 3-D image exceeds the device's maxImageDimension3D of " + std::to_string(max_dim));
    vk::FormatFeatureFlags need = vk::FormatFeatureFlagBits::eTransferDst | vk::FormatFeatureFlagBits::eTransferSrc;
    if (usage & vk::ImageUsageFlagBits::eSampled) need |= vk::FormatFeatureFlagBits::eSampledImage;
    if (usage & vk::ImageUsageFlagBits::eStorage) need |= vk::FormatFeatureFlagBits::eStorageImage;
    if ((ctx.physical().getFormatProperties(format).optimalTilingFeatures & need) != need)
        throw DeviceError(ctx.device_name() + ": format " + vk::to_string(format) + " does not support " + vk::to_string(need));

    usage |= vk::ImageUsageFlagBits::eTransferDst | vk::ImageUsageFlagBits::eTransferSrc;
    image_ = vk::raii::Image(ctx.device(), vk::ImageCreateInfo{.imageType = vk::ImageType::e3D,
                                                               .format = format,
                                                               .extent = {extent[0], extent[1], extent[2]},
                                                               .mipLevels = 1,
                                                               .arrayLayers = 1,
                                                               .samples = vk::SampleCountFlagBits::e1,
                                                               .tiling = vk::ImageTiling::eOptimal,
                                                               .usage = usage,
                                                               .sharingMode = vk::SharingMode::eExclusive,
                                                               .initialLayout = vk::ImageLayout::eUndefined});
    const auto req = image_.getMemoryRequirements();
    ctx.check_allocation(req.size, "a " + std::to_string(extent[0]) + " x " + std::to_string(extent[1]) + " x " + std::to_string(extent[2]) + " 3-D image");
    try {
        memory_ = vk::raii::DeviceMemory(ctx.device(), vk::MemoryAllocateInfo{
            .allocationSize = req.size, .memoryTypeIndex = ctx.memory_type(req.memoryTypeBits, vk::MemoryPropertyFlagBits::eDeviceLocal)});
    } catch (const vk::SystemError& e) {
        throw DeviceError(ctx.device_name() + ": cannot allocate " + io::format_bytes(static_cast<double>(req.size)) +
                          " for a 3-D image (" + e.what() + ")");
    }
    image_.bindMemory(*memory_, 0);
    view_ = vk::raii::ImageView(ctx.device(), vk::ImageViewCreateInfo{.image = *image_, .viewType = vk::ImageViewType::e3D,
                                                                       .format = format, .subresourceRange = whole()});
    // UNDEFINED -> GENERAL once, before any transfer or shader access.
    ctx.submit_and_wait([&](vk::CommandBuffer cmd) {
        const vk::ImageMemoryBarrier b{.srcAccessMask = {},
                                       .dstAccessMask = vk::AccessFlagBits::eTransferWrite | vk::AccessFlagBits::eShaderRead,
                                       .oldLayout = vk::ImageLayout::eUndefined,
                                       .newLayout = layout,
                                       .srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED,
                                       .dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED,
                                       .image = *image_,
                                       .subresourceRange = whole()};
        cmd.pipelineBarrier(vk::PipelineStageFlagBits::eTopOfPipe, vk::PipelineStageFlagBits::eTransfer | vk::PipelineStageFlagBits::eComputeShader,
                            {}, {}, {}, b);
    });
}

void Image3D::upload(std::span<const std::byte> texels, std::size_t staging_bytes) {
    if (texels.size() != byte_size()) throw std::invalid_argument("Image3D::upload: size mismatch");
    const std::size_t slice = texel_size(format_) * extent_[0] * extent_[1];
    const std::uint32_t slab = static_cast<std::uint32_t>(std::max<std::size_t>(1, staging_bytes / slice));
    Buffer staging(*ctx_, std::min<std::size_t>(texels.size(), static_cast<std::size_t>(slab) * slice), vk::BufferUsageFlagBits::eTransferSrc,
                   MemoryUse::upload);
    for (std::uint32_t z0 = 0; z0 < extent_[2]; z0 += slab) {
        const std::uint32_t depth = std::min(slab, extent_[2] - z0);
        staging.upload(texels.subspan(z0 * slice, depth * slice));
        ctx_->submit_and_wait([&](vk::CommandBuffer cmd) {
            const vk::BufferImageCopy region{.bufferOffset = 0, .bufferRowLength = 0, .bufferImageHeight = 0,
                                             .imageSubresource = {vk::ImageAspectFlagBits::eColor, 0, 0, 1},
                                             .imageOffset = {0, 0, static_cast<std::int32_t>(z0)},
                                             .imageExtent = {extent_[0], extent_[1], depth}};
            barrier::compute_to_transfer_write(cmd);  // earlier shaders are done with the old texels
            cmd.copyBufferToImage(staging.handle(), *image_, layout, region);
            // Later submissions read the image in shaders: make the transfer visible to them.
            const vk::MemoryBarrier b{.srcAccessMask = vk::AccessFlagBits::eTransferWrite,
                                      .dstAccessMask = vk::AccessFlagBits::eShaderRead | vk::AccessFlagBits::eTransferRead};
            cmd.pipelineBarrier(vk::PipelineStageFlagBits::eTransfer, vk::PipelineStageFlagBits::eComputeShader | vk::PipelineStageFlagBits::eTransfer,
                                {}, b, {}, {});
        });
    }
}

std::vector<std::byte> Image3D::download(std::size_t staging_bytes) const {
    std::vector<std::byte> out(byte_size());
    const std::size_t slice = texel_size(format_) * extent_[0] * extent_[1];
    const std::uint32_t slab = static_cast<std::uint32_t>(std::max<std::size_t>(1, staging_bytes / slice));
    Buffer staging(*ctx_, std::min<std::size_t>(out.size(), static_cast<std::size_t>(slab) * slice), vk::BufferUsageFlagBits::eTransferDst,
                   MemoryUse::readback);
    for (std::uint32_t z0 = 0; z0 < extent_[2]; z0 += slab) {
        const std::uint32_t depth = std::min(slab, extent_[2] - z0);
        ctx_->submit_and_wait([&](vk::CommandBuffer cmd) {
            // Shader writes (storage images) must land before the copy reads them.
            const vk::MemoryBarrier before{.srcAccessMask = vk::AccessFlagBits::eShaderWrite | vk::AccessFlagBits::eTransferWrite,
                                           .dstAccessMask = vk::AccessFlagBits::eTransferRead};
            cmd.pipelineBarrier(vk::PipelineStageFlagBits::eComputeShader | vk::PipelineStageFlagBits::eTransfer,
                                vk::PipelineStageFlagBits::eTransfer, {}, before, {}, {});
            const vk::BufferImageCopy region{.bufferOffset = 0, .bufferRowLength = 0, .bufferImageHeight = 0,
                                             .imageSubresource = {vk::ImageAspectFlagBits::eColor, 0, 0, 1},
                                             .imageOffset = {0, 0, static_cast<std::int32_t>(z0)},
                                             .imageExtent = {extent_[0], extent_[1], depth}};
            cmd.copyImageToBuffer(*image_, layout, staging.handle(), region);
            const vk::MemoryBarrier after{.srcAccessMask = vk::AccessFlagBits::eTransferWrite, .dstAccessMask = vk::AccessFlagBits::eHostRead};
            cmd.pipelineBarrier(vk::PipelineStageFlagBits::eTransfer, vk::PipelineStageFlagBits::eHost, {}, after, {}, {});
        });
        staging.download(std::span(out).subspan(z0 * slice, depth * slice));
    }
    return out;
}

vk::raii::Sampler make_nearest_sampler(const Context& ctx) {
    return vk::raii::Sampler(ctx.device(), vk::SamplerCreateInfo{.magFilter = vk::Filter::eNearest,
                                                                 .minFilter = vk::Filter::eNearest,
                                                                 .mipmapMode = vk::SamplerMipmapMode::eNearest,
                                                                 .addressModeU = vk::SamplerAddressMode::eClampToEdge,
                                                                 .addressModeV = vk::SamplerAddressMode::eClampToEdge,
                                                                 .addressModeW = vk::SamplerAddressMode::eClampToEdge});
}

}  // namespace vistf::gpu
