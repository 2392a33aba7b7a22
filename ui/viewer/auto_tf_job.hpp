#pragma once
// run_auto_tf on a worker thread (WorkerJob), so the window stays live: the panel reads its
// progress and the D_JS of each Newton evaluation as they land, can cancel it, and collects
// the result. The job uploads the volume for itself (its own DeviceVolume), so it shares
// nothing mutable with the 3-D view that keeps rendering meanwhile.
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "compute/autotf/auto_tf.hpp"
#include "compute/autotf/diagnostics.hpp"
#include "ui/viewer/worker_job.hpp"

namespace vistf::viewer {

class AutoTfJob {
public:
    /// Starts at once; `ctx` must outlive the job, which keeps `volume` alive. `compare`: Fig.
    /// 3.4's six variants (run_auto_tf_comparison, tiles of `tile` pixels) instead of one TF.
    /// `frame`: how the comparison's tiles face the camera (the open file's patient axes).
    AutoTfJob(const gpu::Context& ctx, std::shared_ptr<const VolumeRenderData> volume, AutoTfParams params, bool compare = false, std::uint32_t tile = 192,
              ViewFrame frame = {});

    void cancel() { work_.cancel(); }
    /// Cancels and waits; error() then tells how it ended.
    void stop() { work_.stop(); }
    bool finished() const { return work_.finished(); }
    /// Stage and fraction of it, as run_auto_tf reports them.
    std::pair<std::string, double> progress() const { return work_.progress(); }
    /// D_JS of each evaluation so far.
    std::vector<double> js() const;
    /// Once finished: the result, or the error that stopped it ("cancelled" after cancel()).
    std::optional<AutoTfResult> take_result();
    std::optional<AutoTfComparison> take_comparison();
    std::string error() const { return work_.error(); }

private:
    std::shared_ptr<const VolumeRenderData> volume_;
    mutable std::mutex mutex_;
    std::vector<double> js_;
    std::optional<AutoTfResult> result_;
    std::optional<AutoTfComparison> comparison_;
    WorkerJob work_;  // last: started once the rest exists, stopped (cancelled, joined) first
};

}  // namespace vistf::viewer
