// What the TF tab's Export... does (the panel's button and the script's "export-tf" both
// arrive here as Requests::ExportTf): export_tf on a worker thread, then the files and the
// loss table once it is done, if it still belongs to the volume and TF open.
#include "ui/viewer/viewer_app.hpp"

#include "engine/tf/interop/foreign_tf.hpp"

namespace vistf::viewer {

namespace {

nlohmann::json log_entry(const TfExportJob& job) { return {{"format", name_of(job.request().format)}, {"path", job.request().out.string()}}; }

}  // namespace

void App::start_export(const Requests::ExportTf& request) {
    showing_errors([&] {
        if (!scene_->has_volume()) throw UsageError("open a volume first: the loss is measured on the volume the TF is for");
        if (jobs_.tf_export) throw UsageError("an export is still running");
        const std::filesystem::path out(request.path);
        check_export_path(out, request.format, {scene_->path(), tf_source_, tf_argument_file(state_.tf_path)});
        const TfExportParams params = export_params_for(out, request.format);
        validate(params);
        // The snapshot: the scene's shared preparation (never changed once made) and a copy
        // of the TF; the owner says which volume and TF they were.
        JobOwner owner = current_owner();
        owner.session.reset();  // clusters do not change what an export measures
        jobs_.tf_export = start_tf_export(*ctx_, scene_->render_data_for_tf(), scene_->tf(), params, out, owner);
        set_status(std::string("exporting the TF for ") + name_of(request.format), false);
    }, "export: ");
}

void App::drop_export(const std::string& why) {
    jobs_.tf_export->stop();
    export_log_.push_back(log_entry(*jobs_.tf_export));
    export_log_.back()["dropped"] = why;
    jobs_.tf_export.reset();
    set_status("export dropped (" + why + "): nothing written", false);
}

void App::collect_export() {
    if (!jobs_.tf_export || !jobs_.tf_export->finished()) return;
    const std::unique_ptr<TfExportJob> job = std::move(jobs_.tf_export);
    nlohmann::json entry = log_entry(*job);
    std::optional<std::string> stale;
    std::optional<TfExportResult> result = job->take_result_for(current_owner(), stale);
    const std::string error = job->error();
    if (!stale && (!error.empty() || !result)) {
        entry["error"] = error.empty() ? "nothing came back" : error;
        export_log_.push_back(entry);
        set_status("export: " + entry["error"].get<std::string>(), error != "cancelled");
        return;
    }
    // The files are written here, on the window thread, and not by the job: this thread alone
    // opens volumes and sets TFs, so nothing can change between the owner check and the
    // write. A job checking "still current" before writing would race with an open or an
    // edit landing between its check and its write, and could save a stale TF over the
    // file of the volume or TF now open.
    if (stale) {
        const std::string why = *stale;
        entry["dropped"] = why;
        export_log_.push_back(entry);
        set_status("export dropped (" + why + "): nothing written; export again", false);
        return;
    }
    try {
        write_exported_files(*result, job->request().out);
        last_export_ = report_of(*result, job->request().out);
        last_export_owner_ = job->owner();
        entry.update(to_json(*last_export_));
        set_status(summary(*last_export_), false);
    } catch (const std::exception& e) {  // a folder removed or made read-only meanwhile
        entry["error"] = e.what();
        set_status(std::string("export: ") + e.what(), true);
    }
    export_log_.push_back(entry);
}

}  // namespace vistf::viewer
