#pragma once
// run_auto_tf on a worker thread, so the window stays live: the panel reads its progress and
// the D_JS of each Newton evaluation as they land, can cancel it, and collects the result.
// The job uploads the volume for itself (its own DeviceVolume), so it shares nothing mutable
// with the 3-D view that keeps rendering meanwhile.
#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "compute/autotf/auto_tf.hpp"
#include "compute/autotf/diagnostics.hpp"

namespace vistf::viewer {

class AutoTfJob {
public:
    /// Starts at once; `ctx` must outlive the job, which keeps `volume` alive. `compare`: Fig.
    /// 3.4's six variants (run_auto_tf_comparison, tiles of `tile` pixels) instead of one TF.
    AutoTfJob(const gpu::Context& ctx, std::shared_ptr<const VolumeRenderData> volume, AutoTfParams params, bool compare = false, std::uint32_t tile = 192);
    /// Cancels and waits.
    ~AutoTfJob();
    AutoTfJob(const AutoTfJob&) = delete;
    AutoTfJob& operator=(const AutoTfJob&) = delete;

    void cancel() { cancel_ = true; }
    bool finished() const { return finished_; }
    /// Stage and fraction of it, as run_auto_tf reports them.
    std::pair<std::string, double> progress() const;
    /// D_JS of each evaluation so far.
    std::vector<double> js() const;
    /// Once finished: the result, or the error that stopped it ("cancelled" after cancel()).
    std::optional<AutoTfResult> take_result();
    std::optional<AutoTfComparison> take_comparison();
    std::string error() const;

private:
    struct Watch;
    void run(const gpu::Context& ctx, const VolumeRenderData& volume, AutoTfParams params, bool compare, std::uint32_t tile);
    std::shared_ptr<const VolumeRenderData> volume_;
    mutable std::mutex mutex_;
    std::string stage_ = "starting", error_;
    double fraction_ = 0;
    std::vector<double> js_;
    std::optional<AutoTfResult> result_;
    std::optional<AutoTfComparison> comparison_;
    std::atomic<bool> cancel_{false}, finished_{false};
    std::thread thread_;  // last: started once the rest exists
};

}  // namespace vistf::viewer
