#include "engine/render/gpu_volume.hpp"

#include "engine/io/payload.hpp"
#include "engine/util/errors.hpp"

namespace vistf {

namespace {

/// Texel i of each x row holds the voxels clamp(i - 1) and clamp(i): `channels` values of
/// `bytes` each per voxel, pairs interleaved channel by channel (lo then hi) for levels, or
/// packed lo | hi << 8 into 16-bit channels for the RGBA8 gradient.
std::vector<std::byte> x_pairs(std::span<const std::byte> voxels, std::array<std::uint32_t, 3> dims, std::size_t voxel_bytes) {
    const std::size_t nx = dims[0], rows = std::size_t{dims[1]} * dims[2];
    std::vector<std::byte> out((nx + 1) * rows * 2 * voxel_bytes);
    for (std::size_t r = 0; r < rows; ++r)
        for (std::size_t i = 0; i <= nx; ++i) {
            const std::byte* lo = &voxels[(r * nx + (i == 0 ? 0 : std::min(i - 1, nx - 1))) * voxel_bytes];
            const std::byte* hi = &voxels[(r * nx + std::min(i, nx - 1)) * voxel_bytes];
            std::byte* o = &out[(r * (nx + 1) + i) * 2 * voxel_bytes];
            if (voxel_bytes == 4) {  // RGBA8 -> RGBA16 channels (lo | hi << 8, little-endian)
                for (int c = 0; c < 4; ++c) {
                    o[2 * c] = lo[c];
                    o[2 * c + 1] = hi[c];
                }
            } else {  // R8 -> RG8, R16 -> RG16
                std::copy_n(lo, voxel_bytes, o);
                std::copy_n(hi, voxel_bytes, o + voxel_bytes);
            }
        }
    return out;
}

}  // namespace

std::uint64_t volume_image_bytes(const std::array<std::size_t, 3>& dims, TextureEncoding::Texel texel, VolumeImageLayout layout) {
    const std::uint64_t level = texel == TextureEncoding::Texel::u8 ? 1 : 2;
    switch (layout) {
        case VolumeImageLayout::plain: return std::uint64_t{dims[0]} * dims[1] * dims[2] * (level + 4);           // + RGBA8 gradient
        case VolumeImageLayout::magnitude_only: return std::uint64_t{dims[0]} * dims[1] * dims[2] * (level + 1);  // + R8 |g|
        case VolumeImageLayout::x_pairs: return std::uint64_t{dims[0] + 1} * dims[1] * dims[2] * (2 * level + 8);  // pairs, RGBA16
    }
    return 0;
}

GpuVolumeImages upload_volume_images(const gpu::Context& ctx, const VolumeRenderData& vol, VolumeImageLayout layout) {
    const bool pairs = layout == VolumeImageLayout::x_pairs, magnitude_only = layout == VolumeImageLayout::magnitude_only;
    const double bytes = static_cast<double>(volume_image_bytes({vol.dims[0], vol.dims[1], vol.dims[2]}, vol.encoding.texel, layout) + vol.no_data.size());
    const vk::DeviceSize budget = ctx.device_memory_budget();
    if (bytes > static_cast<double>(budget))
        throw DeviceError(ctx.device_name() + ": the volume and its gradients need " + io::format_bytes(bytes) +
                          ", more than the device memory available (" + io::format_bytes(static_cast<double>(budget)) + ")");
    const bool u8 = vol.encoding.texel == TextureEncoding::Texel::u8;
    GpuVolumeImages g;
    if (vol.no_data.empty()) {
        g.no_data = std::make_unique<gpu::Image3D>(ctx, std::array<std::uint32_t, 3>{1, 1, 1}, vk::Format::eR8Uint);
        g.no_data->upload(std::as_bytes(std::span<const std::uint8_t>(std::array<std::uint8_t, 1>{0})));
    } else {
        g.no_data = std::make_unique<gpu::Image3D>(ctx, vol.dims, vk::Format::eR8Uint);
        g.no_data->upload(std::as_bytes(std::span(vol.no_data)));
    }
    if (pairs) {
        const std::array<std::uint32_t, 3> paired{vol.dims[0] + 1, vol.dims[1], vol.dims[2]};
        g.levels = std::make_unique<gpu::Image3D>(ctx, paired, u8 ? vk::Format::eR8G8Uint : vk::Format::eR16G16Uint);
        g.levels->upload(x_pairs(vol.levels, vol.dims, u8 ? 1 : 2));
        g.gradient = std::make_unique<gpu::Image3D>(ctx, paired, vk::Format::eR16G16B16A16Uint);
        g.gradient->upload(x_pairs(std::as_bytes(std::span(vol.gradient)), vol.dims, 4));
        return g;
    }
    g.levels = std::make_unique<gpu::Image3D>(ctx, vol.dims, u8 ? vk::Format::eR8Uint : vk::Format::eR16Uint);
    g.levels->upload(vol.levels);
    if (magnitude_only) {
        std::vector<std::uint8_t> magnitude(vol.gradient.size() / 4);
        for (std::size_t i = 0; i < magnitude.size(); ++i) magnitude[i] = vol.gradient[4 * i + 3];
        g.gradient = std::make_unique<gpu::Image3D>(ctx, vol.dims, vk::Format::eR8Uint);
        g.gradient->upload(std::as_bytes(std::span(magnitude)));
    } else {
        g.gradient = std::make_unique<gpu::Image3D>(ctx, vol.dims, vk::Format::eR8G8B8A8Uint);
        g.gradient->upload(std::as_bytes(std::span(vol.gradient)));
    }
    return g;
}

}  // namespace vistf
