#include "engine/render/gpu_volume.hpp"

#include "engine/io/payload.hpp"
#include "engine/util/errors.hpp"

namespace vistf {

GpuVolumeImages upload_volume_images(const gpu::Context& ctx, const VolumeRenderData& vol, bool magnitude_only) {
    const double bytes = static_cast<double>(vol.levels.size() + vol.gradient.size() / (magnitude_only ? 4 : 1));
    const vk::DeviceSize heap = ctx.largest_device_heap();
    if (bytes > static_cast<double>(heap))
        throw DeviceError(ctx.device_name() + ": the volume and its gradients need " + io::format_bytes(bytes) +
                          ", more than the device's largest memory heap (" + io::format_bytes(static_cast<double>(heap)) + ")");
    GpuVolumeImages g;
    g.levels = std::make_unique<gpu::Image3D>(ctx, vol.dims, vol.encoding.texel == TextureEncoding::Texel::unorm8 ? vk::Format::eR8Uint : vk::Format::eR16Uint);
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
