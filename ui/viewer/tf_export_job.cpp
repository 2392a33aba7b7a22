#include "ui/viewer/tf_export_job.hpp"

#include "engine/render/device_volume.hpp"

namespace vistf::viewer {

std::unique_ptr<TfExportJob> start_tf_export(const gpu::Context& ctx, std::shared_ptr<const VolumeRenderData> volume, TransferFunction tf, TfExportParams params,
                                             std::filesystem::path out, JobOwner owner) {
    ExportTarget target{std::move(out), params.format};
    return std::make_unique<TfExportJob>(
        "export", std::move(owner),
        [&ctx, volume = std::move(volume), tf = std::move(tf), p = std::move(params)](const Progress& progress, JobLog&) {
            const DeviceVolume device_volume(ctx, *volume);
            return export_tf(device_volume, tf, p, progress);
        },
        std::move(target));
}

}  // namespace vistf::viewer
