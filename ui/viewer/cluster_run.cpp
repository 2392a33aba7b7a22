#include "ui/viewer/cluster_run.hpp"

#include <unistd.h>

#include <cstdio>

#include "compute/cluster/cluster_visibility.hpp"
#include "engine/util/errors.hpp"
#include "ui/viewer/setting_ranges.hpp"
#include "ui/viewer/tf_export_view.hpp"

namespace vistf::viewer {

namespace fs = std::filesystem;

static_assert(setting_range("clusters").max == kMaxClusters, "the tab offers the clusters vistf cluster takes");

ClusterParams run_params(const ClusterRunSettings& s) {
    ClusterParams p = s.params;
    ClusterVisibilityParams& balance = p.overview.balance;
    if (balance.importance == "weights" && s.importance_file.empty()) throw UsageError("importance from a file: give the JSON file of one weight per cluster");
    set_importance(balance, balance.importance == "weights" ? s.importance_file : balance.importance);  // as --importance
    validate(p);
    return p;
}

std::unique_ptr<ClusterRunJob> start_clustering(const gpu::Context& ctx, std::shared_ptr<const Volume> volume, ClusterParams params, std::string input,
                                                JobOwner owner) {
    ClusterRunRequest request{params, input};
    return std::make_unique<ClusterRunJob>(
        "clustering", std::move(owner),
        [&ctx, volume = std::move(volume), p = std::move(params), input = std::move(input)](const Progress& progress, JobLog&) {
            const ClusterResult r = run_clustering(ctx, *volume, p, progress);
            ClusterRunOutcome out;
            out.session = make_session(r, p, input, volume->dims, r.overview);
            out.visibility = r.overview_visibility;
            out.warnings = clustering_warnings(r, p);
            out.seconds = r.timings_s.total;
            return out;  // the features and the sample go with r
        },
        std::move(request));
}

void show_run(ClusterView& v, ClusterRunOutcome outcome, const ClusterParams& params, const std::string& save_path) {
    begin_clusters(v, std::move(outcome.session), "");
    v.run_style = params.overview.style;
    v.visibility = std::move(outcome.visibility);
    v.alpha = params.overview.alpha;
    v.beta = params.overview.beta;
    v.save_path = save_path;
}

std::string default_session_path(const std::string& volume_path) { return beside_volume(volume_path, "_clusters.json", "vistf"); }

void check_session_path(const fs::path& path, const std::vector<std::string>& inputs, const std::string& own_path) {
    if (path.empty()) throw UsageError("give the SESSION.json to save the session to");
    const std::string name = path.filename().string();
    if (!name.ends_with(".json") || name.size() == 5) throw UsageError(path.string() + ": a session is saved as a .json file (with .som.bin and .ids.bin beside it)");
    std::error_code ec;
    const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
    if (!fs::is_directory(folder, ec)) throw UsageError(path.string() + ": the folder " + folder.string() + " does not exist");
    if (::access(folder.c_str(), W_OK) != 0) throw UsageError(path.string() + ": the folder " + folder.string() + " is not writable");
    for (const fs::path& out : {path, session_som_path(path), session_ids_path(path)}) {
        if (fs::is_directory(out, ec)) throw UsageError(out.string() + " is a folder");
        for (const auto& input : inputs)
            if (!input.empty() && fs::equivalent(out, input, ec)) throw UsageError(out.string() + " is a file the viewer read (the volume, the TF or the importance): save elsewhere");
    }
    // Another session (an earlier `vistf cluster` result, say) is not replaced unasked; the
    // session's own file is, as its edits are.
    if (fs::exists(path, ec) && (own_path.empty() || !fs::equivalent(path, own_path, ec)))
        throw UsageError(path.string() + " exists and is another session: choose another name, or delete it first");
}

std::string run_summary(const ClusterRunOutcome& o, const ClusterParams& p) {
    char msg[240];
    const std::string name = fs::path(o.session.input).filename().string();
    if (p.overview.style == OverviewParams::Style::visibility)
        std::snprintf(msg, sizeof msg, "clustered %s: %d clusters in %.1f s; visibility overview, D_JS %.4f -> %.4f; not saved yet", name.c_str(), o.session.centres.k,
                      o.seconds, o.visibility.js_before(), o.visibility.js_after());
    else
        std::snprintf(msg, sizeof msg, "clustered %s: %d clusters in %.1f s; eq. 4.11 overview, D_JS %.4f; not saved yet", name.c_str(), o.session.centres.k, o.seconds,
                      o.visibility.js_after());
    std::string s = msg;
    for (const auto& w : o.warnings) s += "; warning: " + w;
    return s;
}

}  // namespace vistf::viewer
