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
    const double paired_bytes = 2.0 * static_cast<double>(vol_.levels.size() + vol_.gradient.size());
    return paired_bytes <= 0.5 * static_cast<double>(ctx_.largest_device_heap()) && vol_.dims[0] + 1 <= ctx_.limits().maxImageDimension3D;
}

}  // namespace vistf
