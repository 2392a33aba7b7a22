#pragma once
// The clusters tab's clustering of the open volume: `vistf cluster`'s method (run_clustering)
// with its options and defaults, as a viewer Job. The job reads an immutable snapshot (the
// scene's shared volume and a copy of the parameters), reports its stages, can be cancelled,
// and writes no file: its session lands in the tab as if it had been opened, and is written
// only when the tab's "save session" asks (save_session, on the window thread).
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "compute/cluster/session.hpp"
#include "compute/cluster/two_level.hpp"
#include "engine/gpu/context.hpp"
#include "ui/viewer/cluster_view.hpp"
#include "ui/viewer/jobs.hpp"

namespace vistf::viewer {

/// What the tab's run section edits: `vistf cluster`'s options (--clusters, --som, --epochs,
/// --sample, --mode, --features, --seed, --overview STYLE, --importance, --size-floor,
/// --alpha, --beta), their defaults those of ClusterParams.
struct ClusterRunSettings {
    ClusterParams params;
    /// With params.overview.balance.importance "weights": the JSON file of one weight per
    /// cluster (--importance FILE), read when the run starts.
    std::string importance_file;
    /// The tab's run section folds at the next frame (a session has landed: it comes into view).
    bool fold = false;
};

/// The parameters a run takes: the settings', an importance file read. Throws (UsageError,
/// InputError naming the file, InvalidParameter naming the option) before any work.
ClusterParams run_params(const ClusterRunSettings& settings);

/// What a run is asked: its parameters and the volume's path (the session's input).
struct ClusterRunRequest {
    ClusterParams params;
    std::string input;
};

/// A finished run, without the features and the rest of ClusterResult that a session does
/// not keep.
struct ClusterRunOutcome {
    ClusterSession session;                ///< as make_session makes it (the overview: the run's styles)
    ClusterVisibilityResult visibility;    ///< ClusterResult::overview_visibility
    std::vector<std::string> warnings;     ///< clustering_warnings
    double seconds = 0;                    ///< ClusterResult::timings_s.total
};
using ClusterRunJob = Job<ClusterRunOutcome, ClusterRunRequest>;

/// Starts at once; `ctx` must outlive the job, which keeps `volume` alive.
std::unique_ptr<ClusterRunJob> start_clustering(const gpu::Context& ctx, std::shared_ptr<const Volume> volume, ClusterParams params, std::string input,
                                                JobOwner owner);

/// Shows a finished run in the tab as an opened session is shown (every cluster, the run's
/// overview), not saved yet (`path` empty), the sliders at the run's alpha and beta and the
/// "save session" field at `save_path`.
void show_run(ClusterView& v, ClusterRunOutcome outcome, const ClusterParams& params, const std::string& save_path);

/// Where a session made on `volume_path` is saved by default: `<its stem>_clusters.json`
/// beside it (beside_volume).
std::string default_session_path(const std::string& volume_path);

/// Throws UsageError naming `path` when a session cannot be saved there: not a .json file, a
/// folder, in a folder that does not exist, it or one of its sidecars (.som.bin, .ids.bin) is
/// one of `inputs` (the files the viewer read), or it exists and is not `own_path` (the
/// session's own file, which its edits are written to).
void check_session_path(const std::filesystem::path& path, const std::vector<std::string>& inputs, const std::string& own_path = {});

/// The status line of a finished run: "clustered NAME: K clusters; overview STYLE, D_JS a -> b".
std::string run_summary(const ClusterRunOutcome& outcome, const ClusterParams& params);

}  // namespace vistf::viewer
