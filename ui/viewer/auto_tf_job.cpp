#include "ui/viewer/auto_tf_job.hpp"

#include "engine/render/device_volume.hpp"

namespace vistf::viewer {

std::unique_ptr<AutoTfJob> start_auto_tf(const gpu::Context& ctx, std::shared_ptr<const VolumeRenderData> volume, AutoTfParams params, JobOwner owner,
                                         bool compare, std::uint32_t tile, ViewFrame frame) {
    return std::make_unique<AutoTfJob>(compare ? "comparison" : "auto TF", std::move(owner),
                                       [&ctx, volume = std::move(volume), p = std::move(params), compare, tile, frame](const Progress& progress, JobLog& log) mutable {
                                           p.newton.on_evaluation = [&log](int, double js) { log.post(js); };
                                           const DeviceVolume device_volume(ctx, *volume);
                                           AutoTfOutcome out;
                                           if (compare) out.comparison = run_auto_tf_comparison(device_volume, p, tile, progress, 0, frame);
                                           else out.result = run_auto_tf(device_volume, p, progress);
                                           return out;
                                       });
}

}  // namespace vistf::viewer
