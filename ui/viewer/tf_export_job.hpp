#pragma once
// export_tf on a worker thread (WorkerJob), so the window stays live while the loss of every
// format is measured. The job reads an immutable snapshot: the scene's shared preparation of
// the volume (uploaded again for itself, as the auto-TF job does) and its own copy of the TF.
// It writes no file: its result carries the owner it was started for, and the window thread
// writes the files only if that owner is still the current one (see App::collect_export).
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>

#include "compute/interop/tf_export.hpp"
#include "engine/gpu/context.hpp"
#include "ui/viewer/worker_job.hpp"

namespace vistf::viewer {

/// What an export belongs to: the volume as opened (a count, so reopening the same file is
/// another owner) and the TF as it was (a count of the scene's set_tf calls).
struct ExportOwner {
    std::uint64_t volume = 0, tf = 0;
    bool operator==(const ExportOwner&) const = default;
};

class TfExportJob {
public:
    /// Starts at once; `ctx` must outlive the job, which keeps `volume` alive. `out` is where
    /// the main file is to go (the job itself writes nothing).
    TfExportJob(const gpu::Context& ctx, std::shared_ptr<const VolumeRenderData> volume, TransferFunction tf, TfExportParams params,
                std::filesystem::path out, ExportOwner owner);

    void cancel() { work_.cancel(); }
    /// Cancels and waits; error() then tells how it ended.
    void stop() { work_.stop(); }
    bool finished() const { return work_.finished(); }
    std::pair<std::string, double> progress() const { return work_.progress(); }
    /// Once finished: empty when export_tf returned, "cancelled" after cancel(), else what it threw.
    std::string error() const { return work_.error(); }
    /// Once finished: the result (once), or nullopt after an error.
    std::optional<TfExportResult> take_result();
    const ExportOwner& owner() const { return owner_; }
    const std::filesystem::path& out() const { return out_; }
    TfExportFormat format() const { return format_; }

private:
    std::shared_ptr<const VolumeRenderData> volume_;
    const TransferFunction tf_;
    const std::filesystem::path out_;
    const ExportOwner owner_;
    const TfExportFormat format_;
    std::mutex mutex_;
    std::optional<TfExportResult> result_;
    WorkerJob work_;  // last: started once the rest exists, stopped (cancelled, joined) first
};

}  // namespace vistf::viewer
