#include "ui/viewer/tf_export_job.hpp"

#include "engine/render/device_volume.hpp"

namespace vistf::viewer {

TfExportJob::TfExportJob(const gpu::Context& ctx, std::shared_ptr<const VolumeRenderData> volume, TransferFunction tf, TfExportParams params,
                         std::filesystem::path out, ExportOwner owner)
    : volume_(std::move(volume)), tf_(std::move(tf)), out_(std::move(out)), owner_(owner), format_(params.format),
      work_([this, &ctx, p = std::move(params)](const Progress& progress) {
          const DeviceVolume device_volume(ctx, *volume_);
          TfExportResult r = export_tf(device_volume, tf_, p, progress);
          std::lock_guard lock(mutex_);
          result_ = std::move(r);
      }) {}

std::optional<TfExportResult> TfExportJob::take_result() {
    std::lock_guard lock(mutex_);
    return std::exchange(result_, std::nullopt);
}

}  // namespace vistf::viewer
