// What the clusters tab's requests do: open a clustering session (SESSION.json), cluster the
// open volume on a worker thread (run_clustering, cluster_run.hpp) and show its session as if
// it had been opened, save it, show clusters, and edit them (Algorithm 1's weights, saved
// structures) on a copy of the session on a worker thread. A session is written only to its
// own file: the one it was opened from, or the one the tab saved it to.
#include "ui/viewer/viewer_app.hpp"

#include <filesystem>

#include "compute/cluster/overview.hpp"
#include "engine/tf/interop/foreign_tf.hpp"

namespace vistf::viewer {

void App::open_session(const std::string& path) {
    ClusterSession session = load_session(path);
    if (!scene_->has_volume() || scene_->path() != session.input) {
        open(session.input);
        if (!scene_->has_volume() || scene_->path() != session.input) return;  // its error is in the status
    }
    if (scene_->volume().dims != session.dims) throw InputError(session.input + ": its grid differs from the one " + path + " was made on");
    // A running edit belongs to the session as it was opened before (another file, or this one
    // before it was read again): it is stopped, and its owner is stale from here on.
    jobs_.cluster_edit.reset();
    // A clustering run would replace what is opened now: it is cancelled, and dropped when it
    // ends (its owner's session is stale).
    if (jobs_.cluster_run) jobs_.cluster_run->cancel();
    ++session_generation_;
    begin_clusters(state_.clusters, std::move(session), path);
    apply_clusters();
    state_.force_open_panel = "clusters";
    state_.cluster_run.fold = true;
    set_status("opened " + path + ": " + std::to_string(state_.clusters.session->centres.k) + " clusters", false);
}

void App::apply_clusters() {
    const ClusterView& cv = state_.clusters;
    if (cv.session && cv.active) scene_->set_labels(cluster_label_hook(cv.session->ids, shown_styles(cv), scene_->settings.step));
    else if (scene_->has_labels()) scene_->set_labels(std::nullopt);
    view_dirty_ = true;
}

void App::edit_clusters(const std::optional<Requests::ClusterWeight>& weight, const std::optional<std::string>& save_as) {
    ClusterView& cv = state_.clusters;
    showing_errors([&] {
        if (!cv.session) throw UsageError("open a clustering session first");
        if (jobs_.cluster_edit) throw UsageError("a weight edit is still running");
        StructureRequest r;
        const std::vector<int> shown = shown_clusters(cv);
        if (weight) {
            std::vector<int> with;
            for (const int c : shown)
                if (c != weight->cluster) with.push_back(c);
            if (with.empty()) throw UsageError("show the clusters that cluster " + std::to_string(weight->cluster + 1) + "'s weight competes with");
            r.weight = WeightEdit{weight->cluster, weight->weight, with};
        }
        if (save_as) {
            if (shown.empty()) throw UsageError("show the clusters to save as \"" + *save_as + "\"");
            r.show = shown;
            r.save_as = *save_as;
        }
        std::string what;
        if (weight) what = "cluster " + std::to_string(weight->cluster + 1) + " at weight " + std::to_string(weight->weight).substr(0, 4) + ": moved ";
        if (save_as) what = "saved structure \"" + *save_as + "\"; " + what;
        // On a copy of the session, on a worker thread (Algorithm 1 recomputes the involved
        // voxels' features on the GPU): the window keeps drawing the session as it was.
        const gpu::Context* ctx = ctx_.get();
        JobOwner owner = current_owner();
        owner.tf.reset();  // the TF does not change what an edit finds
        jobs_.cluster_edit = std::make_unique<ClusterEditJob>(
            "cluster edit", owner,
            [ctx, volume = scene_->shared_volume(), session = *cv.session, r](const Progress& progress, JobLog&) mutable {
                ClusterEditOutcome out;
                out.outcome = apply_structures(*ctx, *volume, session, r, progress);
                out.session = std::move(session);
                return out;
            },
            what);
        set_status(weight ? "weighting cluster " + std::to_string(weight->cluster + 1) : "saving structure \"" + *save_as + "\"", false);
    });
}

void App::collect_cluster_edit() {
    if (!jobs_.cluster_edit || !jobs_.cluster_edit->finished()) return;
    const std::unique_ptr<ClusterEditJob> job = std::move(jobs_.cluster_edit);
    std::optional<std::string> stale;
    std::optional<ClusterEditOutcome> edit = job->take_result_for(current_owner(), stale);
    ClusterView& cv = state_.clusters;
    if (stale || !edit || !cv.session) {
        const std::string error = job->error();
        set_status(stale ? "cluster edit dropped (" + *stale + "): nothing written" : error.empty() ? "the clustering session was closed" : error,
                   !stale && !error.empty() && error != "cancelled");
        return;
    }
    showing_errors([&] {
        cv.session = std::move(edit->session);
        if (edit->outcome.moved_voxels > 0) cv.visibility.reset();  // measured on the clusters before the edit
        const bool write = edit->outcome.session_changed && !cv.path.empty();  // a run's session is written when saved
        if (write) save_session(cv.path, *cv.session);
        std::string what = job->request();
        if (what.ends_with("moved ")) what += std::to_string(edit->outcome.moved_voxels) + " voxels; ";
        apply_clusters();
        set_status(what + (write ? "wrote " + cv.path : std::string("the session is not saved yet")), false);
    });
}

void App::save_structures() {
    ClusterView& cv = state_.clusters;
    showing_errors([&] {
        if (!cv.session) throw UsageError("open a clustering session first");
        if (jobs_.cluster_edit) throw UsageError("a weight edit is running: its copy of the session would write over this; edit after it");
        if (cv.path.empty()) {
            set_status("structures edited; the session is not saved yet", false);
            return;
        }
        save_session(cv.path, *cv.session);
        set_status("wrote " + cv.path, false);
    });
}

void App::start_clustering() {
    showing_errors([&] {
        if (!scene_->has_volume()) throw UsageError("open a volume to cluster first");
        if (jobs_.cluster_run) throw UsageError("a clustering is still running");
        const ClusterParams p = run_params(state_.cluster_run);  // an importance file is read, and everything checked, now
        // The snapshot: the scene's volume (immutable, shared) and a copy of the parameters.
        // The owner: the volume, and the session open now, which the result would replace.
        JobOwner owner;
        owner.volume = scene_->volume_generation();
        owner.session = session_generation_;
        jobs_.cluster_run = viewer::start_clustering(*ctx_, scene_->shared_volume(), p, scene_->path(), owner);
        set_status("clustering " + std::filesystem::path(scene_->path()).filename().string() + " into " + std::to_string(p.clusters) + " clusters (SOM " +
                       std::to_string(p.som.size) + " x " + std::to_string(p.som.size) + ", " + name_of(p.overview.style) + " overview)",
                   false);
    }, "clustering: ");
}

void App::collect_clustering() {
    if (!jobs_.cluster_run || !jobs_.cluster_run->finished()) return;
    const std::unique_ptr<ClusterRunJob> job = std::move(jobs_.cluster_run);
    std::optional<std::string> stale;
    std::optional<ClusterRunOutcome> out = job->take_result_for(current_owner(), stale);
    if (!out) {
        const std::string error = job->error();
        set_status(stale ? "clustering dropped (" + *stale + ")" : error == "cancelled" ? "clustering cancelled" : "clustering: " + error,
                   !stale && error != "cancelled");
        return;
    }
    // As open_session: a weight edit of the session shown before belongs to it.
    jobs_.cluster_edit.reset();
    ++session_generation_;
    const ClusterParams& p = job->request().params;
    const std::string summary = run_summary(*out, p);
    show_run(state_.clusters, std::move(*out), p, default_session_path(job->request().input));
    apply_clusters();
    state_.force_open_panel = "clusters";
    state_.cluster_run.fold = true;
    set_status(summary, false);
}

void App::save_session_as(const std::string& path) {
    ClusterView& cv = state_.clusters;
    showing_errors([&] {
        if (!cv.session) throw UsageError("no clustering session to save");
        if (jobs_.cluster_edit) throw UsageError("a weight edit is running: save after it");
        // Every file the viewer read is an input not to write over (as the TF export's are).
        check_session_path(path, {scene_->path(), cv.session->input, tf_source_, tf_argument_file(state_.tf_path), state_.cluster_run.importance_file},
                           cv.path);
        save_session(path, *cv.session);
        cv.path = cv.save_path = path;
        set_status("wrote " + path + " (with its .som.bin and .ids.bin); edits are saved there", false);
    }, "save session: ");
}

}  // namespace vistf::viewer
