#include "ui/viewer/auto_tf_job.hpp"

#include "engine/render/device_volume.hpp"
#include "engine/util/errors.hpp"

namespace vistf::viewer {

struct AutoTfJob::Watch : Progress {
    AutoTfJob& job;
    explicit Watch(AutoTfJob& j) : job(j) {}
    void report(std::string_view stage, double fraction) const override {
        std::lock_guard lock(job.mutex_);
        job.stage_ = stage;
        job.fraction_ = fraction;
    }
    bool cancelled() const override { return job.cancel_; }
};

AutoTfJob::AutoTfJob(const gpu::Context& ctx, std::shared_ptr<const VolumeRenderData> volume, AutoTfParams params, bool compare, std::uint32_t tile)
    : volume_(std::move(volume)), thread_([this, &ctx, p = std::move(params), compare, tile]() mutable { run(ctx, *volume_, std::move(p), compare, tile); }) {}

AutoTfJob::~AutoTfJob() {
    cancel_ = true;
    if (thread_.joinable()) thread_.join();
}

void AutoTfJob::run(const gpu::Context& ctx, const VolumeRenderData& volume, AutoTfParams params, bool compare, std::uint32_t tile) {
    params.newton.on_evaluation = [this](int, double js) {
        std::lock_guard lock(mutex_);
        js_.push_back(js);
    };
    try {
        const Watch watch(*this);
        const DeviceVolume device_volume(ctx, volume);
        if (compare) {
            AutoTfComparison c = run_auto_tf_comparison(device_volume, params, tile, watch);
            std::lock_guard lock(mutex_);
            comparison_ = std::move(c);
        } else {
            AutoTfResult r = run_auto_tf(device_volume, params, watch);
            std::lock_guard lock(mutex_);
            result_ = std::move(r);
        }
    } catch (const Cancelled&) {
        std::lock_guard lock(mutex_);
        error_ = "cancelled";
    } catch (const std::exception& e) {
        std::lock_guard lock(mutex_);
        error_ = e.what();
    }
    finished_ = true;
}

std::pair<std::string, double> AutoTfJob::progress() const {
    std::lock_guard lock(mutex_);
    return {stage_, fraction_};
}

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

std::string AutoTfJob::error() const {
    std::lock_guard lock(mutex_);
    return error_;
}

}  // namespace vistf::viewer
