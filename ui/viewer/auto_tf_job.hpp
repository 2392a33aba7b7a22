#pragma once
// run_auto_tf (or Fig. 3.4's six-variant comparison) as a viewer Job: the panel reads its
// progress and the D_JS of each Newton evaluation as they land (the job's log), can cancel it,
// and the window collects the result while the volume it was made for is still open. The job
// uploads the volume for itself (its own DeviceVolume) from the scene's immutable
// preparation, so it shares nothing mutable with the 3-D view that keeps rendering meanwhile.
#include <cstdint>
#include <memory>
#include <optional>

#include "compute/autotf/auto_tf.hpp"
#include "compute/autotf/diagnostics.hpp"
#include "ui/viewer/jobs.hpp"

namespace vistf::viewer {

struct AutoTfOutcome {
    std::optional<AutoTfResult> result;          ///< one TF
    std::optional<AutoTfComparison> comparison;  ///< or the six variants
};
using AutoTfJob = Job<AutoTfOutcome>;

/// Starts at once; `ctx` must outlive the job, which keeps `volume` alive. `compare`: the six
/// variants (run_auto_tf_comparison, tiles of `tile` pixels) instead of one TF. `frame`: how
/// the comparison's tiles face the camera (the open file's patient axes).
std::unique_ptr<AutoTfJob> start_auto_tf(const gpu::Context& ctx, std::shared_ptr<const VolumeRenderData> volume, AutoTfParams params, JobOwner owner,
                                         bool compare = false, std::uint32_t tile = 192, ViewFrame frame = {});

}  // namespace vistf::viewer
