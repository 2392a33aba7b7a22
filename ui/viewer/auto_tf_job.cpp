#include "ui/viewer/auto_tf_job.hpp"

#include "engine/render/device_volume.hpp"

namespace vistf::viewer {

AutoTfJob::AutoTfJob(const gpu::Context& ctx, std::shared_ptr<const VolumeRenderData> volume, AutoTfParams params, bool compare, std::uint32_t tile,
                     ViewFrame frame)
    : volume_(std::move(volume)), work_([this, &ctx, p = std::move(params), compare, tile, frame](const Progress& progress) mutable {
          p.newton.on_evaluation = [this](int, double js) {
              std::lock_guard lock(mutex_);
              js_.push_back(js);
          };
          const DeviceVolume device_volume(ctx, *volume_);
          if (compare) {
              AutoTfComparison c = run_auto_tf_comparison(device_volume, p, tile, progress, 0, frame);
              std::lock_guard lock(mutex_);
              comparison_ = std::move(c);
          } else {
              AutoTfResult r = run_auto_tf(device_volume, p, progress);
              std::lock_guard lock(mutex_);
              result_ = std::move(r);
          }
      }) {}

std::vector<double> AutoTfJob::js() const {
    std::lock_guard lock(mutex_);
    return js_;
}

std::optional<AutoTfResult> AutoTfJob::take_result() {
    std::lock_guard lock(mutex_);
    return std::exchange(result_, std::nullopt);
}

std::optional<AutoTfComparison> AutoTfJob::take_comparison() {
    std::lock_guard lock(mutex_);
    return std::exchange(comparison_, std::nullopt);
}

}  // namespace vistf::viewer
