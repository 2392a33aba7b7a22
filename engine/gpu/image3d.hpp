#pragma once
// A 3-D image in device memory (volumes, label volumes, multiplier volumes), sampled with
// trilinear filtering or written as a storage image. Uploads go through a bounded staging
// buffer slab by slab, so a volume larger than any single buffer still fits.
//
// Layout: the image is kept in VK_IMAGE_LAYOUT_GENERAL after upload. GENERAL is valid for
// sampling, storage access and transfers alike, which keeps barriers simple; on the
// devices we target it costs nothing measurable for read-mostly volumes.
#include <array>
#include <span>

#include "engine/gpu/context.hpp"

namespace vistf::gpu {

std::size_t texel_size(vk::Format format);

class Image3D {
public:
    /// Throws DeviceError when an extent exceeds maxImageDimension3D, the format lacks the
    /// features the usage needs, or memory runs out; the message names the limit.
    Image3D(const Context& ctx, std::array<std::uint32_t, 3> extent, vk::Format format,
            vk::ImageUsageFlags usage = vk::ImageUsageFlagBits::eSampled);

    /// Staging buffers stay well under lavapipe's 128 MiB maxStorageBufferRange.
    static constexpr std::size_t default_staging_bytes = 64ull << 20;

    /// Uploads all texels (x fastest), tightly packed, in z-slabs of at most
    /// `staging_bytes`; waits for completion.
    void upload(std::span<const std::byte> texels, std::size_t staging_bytes = default_staging_bytes);
    /// Reads all texels back (in slabs, as upload); waits for completion.
    std::vector<std::byte> download(std::size_t staging_bytes = default_staging_bytes) const;

    vk::Image image() const { return *image_; }
    vk::ImageView view() const { return *view_; }
    vk::Format format() const { return format_; }
    std::array<std::uint32_t, 3> extent() const { return extent_; }
    std::size_t byte_size() const { return texel_size(format_) * extent_[0] * extent_[1] * extent_[2]; }
    static constexpr vk::ImageLayout layout = vk::ImageLayout::eGeneral;

private:
    const Context* ctx_;
    vk::raii::Image image_{nullptr};
    vk::raii::DeviceMemory memory_{nullptr};
    vk::raii::ImageView view_{nullptr};
    vk::Format format_;
    std::array<std::uint32_t, 3> extent_;
};

/// Nearest, clamp-to-edge: for texelFetch, and valid for integer formats too.
vk::raii::Sampler make_nearest_sampler(const Context& ctx);

}  // namespace vistf::gpu
