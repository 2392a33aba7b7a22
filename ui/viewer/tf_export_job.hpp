#pragma once
// export_tf as a viewer Job, so the window stays live while the loss of every format is
// measured. The job reads an immutable snapshot: the scene's shared preparation of the volume
// (uploaded again for itself, as the auto-TF job does) and its own copy of the TF. It writes no
// file: the window thread writes them only while the job's owner (the volume and TF it was
// started for) is still what is open (see App::collect_export).
#include <filesystem>
#include <memory>

#include "compute/interop/tf_export.hpp"
#include "engine/gpu/context.hpp"
#include "ui/viewer/jobs.hpp"

namespace vistf::viewer {

/// Where the export's main file is to go, and its format: what the job was asked.
struct ExportTarget {
    std::filesystem::path out;
    TfExportFormat format{};
};
using TfExportJob = Job<TfExportResult, ExportTarget>;

/// Starts at once; `ctx` must outlive the job, which keeps `volume` alive.
std::unique_ptr<TfExportJob> start_tf_export(const gpu::Context& ctx, std::shared_ptr<const VolumeRenderData> volume, TransferFunction tf, TfExportParams params,
                                             std::filesystem::path out, JobOwner owner);

}  // namespace vistf::viewer
