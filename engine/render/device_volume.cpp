#include "engine/render/device_volume.hpp"

namespace vistf {

DeviceVolume::DeviceVolume(const gpu::Context& ctx, const VolumeRenderData& vol) : ctx_(ctx), vol_(vol) {}

const GpuVolumeImages& DeviceVolume::images(VolumeImageLayout layout) const {
    auto& slot = layouts_[static_cast<std::size_t>(layout)];
    if (!slot) {
        slot = std::make_unique<GpuVolumeImages>(upload_volume_images(ctx_, vol_, layout));
        ++uploads_;
    }
    return *slot;
}

bool DeviceVolume::x_pairs_fit() const {
    // Pairs double the images; the gradient image (RGBA16 per pair) is the largest allocation.
    const double paired_bytes = 2.0 * static_cast<double>(vol_.levels.size() + vol_.gradient.size());
    const double gradient_image = 8.0 * (vol_.dims[0] + 1.0) * vol_.dims[1] * vol_.dims[2];
    return paired_bytes <= 0.5 * static_cast<double>(ctx_.device_memory_budget()) &&
           gradient_image <= static_cast<double>(ctx_.max_allocation()) && vol_.dims[0] + 1 <= ctx_.limits().maxImageDimension3D;
}

}  // namespace vistf
