// What the viewer's requests do: open volumes and TFs, start and collect the jobs (auto TF,
// attention; clustering sessions, runs and edits: controller_clusters.cpp; rules:
// controller_rules.cpp; the TF export: controller_export.cpp). Panels and scripts both arrive here.
#include "ui/viewer/viewer_app.hpp"

#include <filesystem>

#include "compute/attention/image_files.hpp"
#include "engine/io/dicomdir.hpp"
#include "engine/tf/interop/foreign_tf.hpp"
#include "engine/tf/presets.hpp"

namespace vistf::viewer {

TransferFunction App::read_tf(const std::string& path_or_name) const {
    return scene_->has_volume() ? load_tf_for(path_or_name, scene_->volume()) : load_tf_or_preset(path_or_name);
}

void App::load_tf(const std::string& path_or_name) {
    const TransferFunction tf = read_tf(path_or_name);
    set_tf(tf, path_or_name);
    tf_source_ = tf_argument_file(path_or_name);
    warn_about_fit(path_or_name, tf);
}

void App::open(const std::string& path) {
    showing_errors([&] {
        if (path.ends_with(".json") && is_cluster_session(path)) {
            open_session(path);
            return;
        }
        if (path.ends_with(".json") || path.ends_with(".vp") || tf_argument_file(path) != path) {  // FILE:NAME too
            // A TF (vistf's or another tool's); the volume it was made for comes along.
            TransferFunction tf = read_tf(path);
            if (const auto named = provenance_input(tf)) {
                const std::string input = *named;
                std::error_code ec;  // TFs name their volume absolute; the scene may have opened it by another name
                const bool open_already = scene_->has_volume() && (scene_->path() == input || std::filesystem::equivalent(scene_->path(), input, ec));
                if (!open_already) {
                    open(input);
                    tf = read_tf(path);  // again, for the volume now open (its spacing, its fit)
                }
            }
            set_tf(tf, path);
            tf_source_ = tf_argument_file(path);
            state_.tf_path = path;
            return;
        }
        io::ReadOptions read;
        if (io::dicomdir_at(path)) read.series = state_.open_series;  // the file tab's series field (--series)
        scene_->open(path, read);  // throws, keeping the volume open before, and its jobs, on a bad file
        stop_jobs();  // their results belong to the volume open before
        begin_rules(state_.rules, scene_->volume().dims);
        if (state_.clusters.session && state_.clusters.session->input != path) {  // made on another volume
            state_.clusters = ClusterView{};
            ++session_generation_;
        }
        const auto& dims = scene_->volume().dims;
        for (int a = 0; a < 3; ++a) state_.slice[a] = static_cast<int>(dims[a] / 2);
        reset_slices();
        state_.open_path = path;
        view_dirty_ = true;
        histogram_.reset();
        comparison_.reset();
        last_js_.clear();
        apply_preset(state_.tf_label);  // a preset is refitted to this volume (HU, percentiles); a file stays
        set_status("opened " + path, false);
    });
}

void App::apply_preset(const std::string& name) {
    const auto tf = scene_->has_volume() ? fit_preset(name, scene_->volume()) : find_preset(name);
    if (!tf) return;
    set_tf(*tf, name);
    if (tf->provenance.contains("fit")) set_status("transfer function: " + name + " (" + tf->provenance["fit"]["reason"].get<std::string>() + ")", false);
    warn_about_fit(name, *tf);
}

void App::warn_about_fit(const std::string& path_or_name, const TransferFunction& tf) {
    if (!scene_->has_volume()) return;
    // As `vistf render --tf` warns: a preset made for other data, or a file far from its values.
    const auto warnings = tf_fit_warnings(choose_tf(path_or_name), tf, scene_->volume(), scene_->path());
    for (const auto& w : warnings) std::fprintf(stderr, "vistf-viewer: warning: %s\n", w.c_str());
    if (!warnings.empty()) set_status("transfer function: " + std::filesystem::path(path_or_name).filename().string() + "; warning: " + warnings.front(), false);
}

void App::reset_slices() {
    const auto w = scene_->default_window();
    state_.window = w[0];
    state_.level = w[1];
    slices_dirty_ = true;
}

void App::set_tf(const TransferFunction& tf, const std::string& what, bool from_editor) {
    scene_->set_tf(tf);
    if (!from_editor) begin_editing(state_.editor, tf);
    state_.tf_label = std::filesystem::path(what).filename().string();
    view_dirty_ = true;
    set_status("transfer function: " + what, false);
}

void App::run_attention() {
    AttentionView& av = state_.attention;
    showing_errors([&] {
        if (av.fixation_files.empty()) throw UsageError("add the fixation files first");
        if (jobs_.attention) throw UsageError("an analysis is still running");
        std::string name = av.stimulus;
        std::optional<attention::RgbImage> stimulus;
        JobOwner owner;
        if (av.image_path.empty()) {
            if (view_pixels_.width == 0) throw UsageError("no image given and no 3-D view to take as the stimulus");
            stimulus = rgb_of(view_pixels_);
            owner.volume = scene_->volume_generation();  // the view as it is now
        } else if (name.empty()) {
            name = std::filesystem::path(av.image_path).filename().string();
        }
        // A snapshot: the parameters and the stimulus (or its file) as they are now.
        jobs_.attention = std::make_unique<AttentionJob>(
            "attention", owner,
            [params = attention_params(av, name), image_path = av.image_path, stimulus = std::move(stimulus), name](const Progress& progress, JobLog&) {
                const attention::RgbImage image = stimulus ? *stimulus : attention::read_rgb_image(image_path);
                return analyse(image, params, name, progress);
            });
        set_status("attention: analysing " + (name.empty() ? std::string("the 3-D view") : name), false);
    }, "attention: ");
}

void App::collect_attention() {
    if (!jobs_.attention || !jobs_.attention->finished()) return;
    const std::unique_ptr<AttentionJob> job = std::move(jobs_.attention);
    std::optional<std::string> stale;
    std::optional<AttentionAnalysis> out = job->take_result_for(current_owner(), stale);
    if (!out) {
        const std::string error = job->error();
        set_status("attention: " + (stale ? "dropped (" + *stale + ")" : error), !stale && error != "cancelled");
        return;
    }
    show(state_.attention, std::move(*out));
    attention_fitted_ = {};
    set_status("attention: " + attention_summary(state_.attention), false);
}

void App::collect_job() {
    if (!jobs_.auto_tf || !jobs_.auto_tf->finished()) return;
    const std::unique_ptr<AutoTfJob> job = std::move(jobs_.auto_tf);
    std::optional<std::string> stale;
    std::optional<AutoTfOutcome> out = job->take_result_for(current_owner(), stale);
    if (!out) {
        const std::string error = job->error();
        set_status(job->what() + (stale ? " dropped (" + *stale + ")" : ": " + error), !stale && error != "cancelled");
    } else if (out->comparison) {
        comparison_ = std::move(*out->comparison);
        comparison_sheet_ = Pixels{comparison_->sheet.width, comparison_->sheet.height, comparison_->sheet.to_rgba8()};
        set_status("compared the six variants (int, gmag, occ-int / occ-gmag, prop-int, prop-gmag)", false);
    } else if (AutoTfResult* r = out->result ? &*out->result : nullptr) {
        last_js_ = r->js_divergence();
        // At the most pixels per bin that fit the panel (less a scrollbar), never shown shrunk:
        // its axis labels keep the size they are drawn at.
        const IgmHistogram& h = r->histograms.colour;
        RgbaImage picture = histogram_picture(h, &r->colors, 1);
        const int available = state_.panel_content_width - static_cast<int>(ImGui::GetStyle().ScrollbarSize);
        if (const int scale = pixels_per_bin(h.intensity_bins, static_cast<int>(picture.width), available); scale > 1) picture = histogram_picture(h, &r->colors, scale);
        histogram_ = Pixels{picture.width, picture.height, picture.to_rgba8()};
        histogram_scaled_ = {};
        char msg[160];
        if (last_js_.empty()) std::snprintf(msg, sizeof msg, "auto TF done");
        else
            std::snprintf(msg, sizeof msg, "auto TF done: D_JS %.4f -> %.4f (opacity scale %.2f)", last_js_.front(), r->js_divergence_shown(),
                          r->level ? r->level->scale : 1.0);
        set_tf(r->tf, "auto TF");
        set_status(msg, false);
    }
}

void App::handle(const Requests& r) {
    if (r.open) open(*r.open);
    if (r.preset) {
        apply_preset(*r.preset);
    }
    if (r.tf_edited) set_tf(edited_tf(state_.editor, scene_->tf()), "edited", true);
    if (r.clusters_changed) apply_clusters();
    if (r.run_attention) run_attention();
    if (r.learn_rules) start_rules(std::nullopt);
    if (r.load_rules) start_rules(*r.load_rules);
    if (r.cancel_rules && jobs_.rules) jobs_.rules->cancel();
    if (r.cancel_attention && jobs_.attention) jobs_.attention->cancel();
    if (r.rules_changed) apply_rules_view();
    if (r.rules_painted) slices_dirty_ = true;
    if (r.save_rules) {
        showing_errors([&] {
            if (!state_.rules.rules) throw UsageError("rules: learn or load rules before saving them");
            save_rule_template(*r.save_rules, *state_.rules.rules);
            set_status("wrote " + *r.save_rules, false);
        });
    }
    if (r.cluster_weight || r.save_structure) edit_clusters(r.cluster_weight, r.save_structure);
    if (r.structures_edited) save_structures();
    if (r.run_clustering) start_clustering();
    if (r.cancel_clustering && jobs_.cluster_run) jobs_.cluster_run->cancel();
    if (r.save_session) save_session_as(*r.save_session);  // after the edits above: it saves what they made
    if (r.load_tf) {
        showing_errors([&] {
            load_tf(*r.load_tf);
        });
    }
    if (r.save_tf) {
        showing_errors([&] {
            if (!scene_->has_volume()) throw UsageError("open a volume before saving its TF");
            save_transfer_function(*r.save_tf, pin_domains(scene_->tf(), scene_->render_data()));
            set_status("wrote " + *r.save_tf, false);
        });
    }
    if (r.reset_camera) {
        state_.camera = CameraSpec{};
        camera_changed();
    }
    if (r.view_changed) camera_changed();
    if (r.slices_changed) slices_dirty_ = true;
    if (r.reset_window && scene_->has_volume()) reset_slices();
    if (r.cancel_auto_tf && jobs_.auto_tf) jobs_.auto_tf->cancel();
    if (r.use_variant && comparison_) {
        for (const auto& v : comparison_->variants)
            if (v.target == *r.use_variant) set_tf(v.tf, "auto TF (" + v.target + ")");
    }
    if (r.export_tf) start_export(*r.export_tf);  // after the TF edits above: it exports the TF they made
    if (r.cancel_export && jobs_.tf_export) jobs_.tf_export->cancel();
    if ((r.run_auto_tf || r.run_comparison) && !jobs_.auto_tf) {
        if (!scene_->has_volume()) {
            set_status("open a volume before running auto TF", true);
        } else {
            AutoTfParams p;
            const AutoTfSettings& s = state_.auto_tf;
            p.target = kAutoTfTargets[std::clamp(s.target, 0, 3)];
            p.target_params.threshold = s.threshold;
            if (s.use_prior) {
                p.target_params.prior_intensity = s.prior_intensity;
                p.target_params.prior_sigma = s.prior_sigma;
            }
            p.newton.iterations = s.iterations;
            p.opacity_scale = s.raise_opacity ? kAutoOpacityScale : 1.0;
            p.source = scene_->path();  // the TF names its volume (absolute), as the CLI's does
            showing_errors([&] {
                validate(p);
                JobOwner owner;
                owner.volume = scene_->volume_generation();
                jobs_.auto_tf = start_auto_tf(*ctx_, scene_->shared_render_data(), p, owner, r.run_comparison, 192, scene_->frame());
                set_status(r.run_comparison ? "comparing the six variants" : "auto TF running", false);
            });
        }
    }
}

}  // namespace vistf::viewer
