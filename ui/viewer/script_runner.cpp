// Script actions: each one as the panel or the mouse would do it, and the script's pace
// (waits, frames, screenshots).
#include "ui/viewer/viewer_app.hpp"

#include <algorithm>

#include "engine/tf/presets.hpp"
#include "engine/tf/tf_widgets.hpp"
#include "ui/viewer/camera_control.hpp"

namespace vistf::viewer {

void App::run_action(const Action& a) {
    const auto& v = a.arg;
    if (a.kind == "open") open(v.get<std::string>());
    else if (a.kind == "tf") {
        showing_errors([&] {
            load_tf(v.get<std::string>());
        });
    } else if (a.kind == "save-tf") {
        Requests r;
        r.save_tf = v.get<std::string>();
        handle(r);
    } else if (a.kind == "camera") {
        CameraSpec& c = state_.camera;
        if (v.contains("view")) {
            if (!is_axis_view(v["view"].get<std::string>())) throw UsageError(a.where + ": unknown view " + v["view"].dump());
            c.axis_view = v["view"].get<std::string>();
        }
        if (v.contains("azimuth") || v.contains("elevation")) c = orbit_equivalent(c);
        if (v.contains("azimuth")) c.azimuth_deg = v["azimuth"].get<double>();
        if (v.contains("elevation")) c.elevation_deg = v["elevation"].get<double>();  // the script's check keeps these in range
        if (v.contains("zoom")) c.zoom = v["zoom"].get<double>();
        if (v.contains("ortho")) c.orthographic = v["ortho"].get<bool>();
        camera_changed();
    } else if (a.kind == "drag") {
        apply_drag(v.value("button", std::string("left")), v["dx"].get<double>(), v["dy"].get<double>(), shown_layout_.view.height);
    } else if (a.kind == "tf-widget" || a.kind == "tf-curve" || a.kind == "tf-click" || a.kind == "tf-drag") {
        TfEditor& ed = state_.editor;
        if (a.kind == "tf-widget") add_widget(ed, parse_widgets(nlohmann::json::array({v}), a.where).front());
        else if (a.kind == "tf-curve") start_curve(ed);
        else if (a.kind == "tf-click") click(ed, v[0].get<double>(), v[1].get<double>());
        else drag(ed, v["from"][0].get<double>(), v["from"][1].get<double>(), v["to"][0].get<double>(), v["to"][1].get<double>());
        Requests r;
        r.tf_edited = true;
        handle(r);
    } else if (a.kind == "attention") {
        AttentionView& av = state_.attention;
        if (v.contains("fixations")) av.fixation_files = v["fixations"].get<std::vector<std::string>>();
        av.image_path = v.value("image", std::string());
        av.aoi_path = v.value("aoi", std::string());
        av.stimulus = v.value("stimulus", std::string());
        av.stimulus_msg = v.value("stimulus-msg", std::string());
        if (v.contains("eye")) {
            const auto it = std::find(std::begin(kEyeChoices), std::end(kEyeChoices), v["eye"].get<std::string>());
            if (it == std::end(kEyeChoices)) throw UsageError(a.where + ": \"eye\" takes dominant, left, right or both");
            av.eye = static_cast<int>(it - std::begin(kEyeChoices));
        }
        if (v.contains("cutoff")) av.cutoff = v["cutoff"].get<double>();
        av.show = true;
        run_attention();
    } else if (a.kind == "rules-paint") {
        RulesView& rv = state_.rules;
        if (!scene_->has_volume()) throw UsageError(a.where + ": \"rules-paint\" needs an open volume");
        const bool erase = rv.erase;
        const double brush = rv.brush;
        rv.erase = v.value("erase", false);
        rv.brush = v.value("radius", rv.brush);
        paint(rv, v["slice"].get<std::size_t>(), v["at"][0].get<double>(), v["at"][1].get<double>());
        rv.erase = erase;
        rv.brush = brush;
        state_.slice[rv.axis] = v["slice"].get<int>();
        slices_dirty_ = true;
    } else if (a.kind == "rules-click") {
        if (!paint_at(v[0].get<double>(), v[1].get<double>())) throw UsageError(a.where + ": (" + v[0].dump() + ", " + v[1].dump() + ") is not on the labelled slice's view");
    } else if (a.kind == "rules-learn") {
        start_rules(std::nullopt);
    } else if (a.kind == "rules-load") {
        start_rules(v.get<std::string>());
    } else if (a.kind == "rules-save") {
        Requests r;
        r.save_rules = v.get<std::string>();
        handle(r);
    } else if (a.kind == "cluster-weight") {
        edit_clusters(Requests::ClusterWeight{v["cluster"].get<int>() - 1, v["weight"].get<float>()}, std::nullopt);
    } else if (a.kind == "cluster-save") {
        edit_clusters(std::nullopt, v.get<std::string>());
    } else if (a.kind == "cluster-fuse" || a.kind == "cluster-rename" || a.kind == "cluster-recolour") {
        ClusterView& cv = state_.clusters;
        if (!cv.session) throw UsageError(a.where + ": \"" + a.kind + "\" needs an open clustering session");
        if (a.kind == "cluster-fuse") {
            if (!show_fused(cv, v.get<std::vector<std::string>>())) throw UsageError(a.where + ": a structure named there is not saved in the session");
            cv.active = true;
            apply_clusters();
        } else {
            if (a.kind == "cluster-rename") rename_structure(cv, v["from"].get<std::string>(), v["to"].get<std::string>());
            else restyle_structure(cv, v["name"].get<std::string>(), v["rgb"].get<std::array<float, 3>>(), v["opacity"].get<float>());
            save_structures();
            apply_clusters();
        }
    } else if (a.kind == "cluster-toggle" || a.kind == "cluster-structure") {
        ClusterView& cv = state_.clusters;
        if (!cv.session) throw UsageError(a.where + ": \"" + a.kind + "\" needs an open clustering session");
        if (a.kind == "cluster-toggle") {
            const int id = v.get<int>();
            if (id < 1 || id > cv.session->centres.k)
                throw UsageError(a.where + ": cluster " + std::to_string(id) + " is not in 1.." + std::to_string(cv.session->centres.k));
            toggle(cv, id - 1);
        } else if (!show_structure(cv, v.get<std::string>())) {
            throw UsageError(a.where + ": the session has no structure \"" + v.get<std::string>() + "\"");
        }
        cv.active = true;
        apply_clusters();
    } else if (a.kind == "scroll") {
        zoom(state_.camera, v.get<double>());
        camera_changed();
    } else if (a.kind == "panel") {
        state_.force_open_panel = v.get<std::string>();
    } else if (a.kind == "set") {
        const std::string name = v["name"].get<std::string>();
        const auto& x = v["value"];
        const auto num = [&] {
            if (!x.is_number()) throw UsageError(a.where + ": \"" + name + "\" takes a number");
            return x.get<double>();
        };
        const auto flag = [&] {
            if (!x.is_boolean()) throw UsageError(a.where + ": \"" + name + "\" takes true or false");
            return x.get<bool>();
        };
        AutoTfSettings& s = state_.auto_tf;
        if (name == "window") state_.window = std::max(num(), 1e-9), slices_dirty_ = true;
        else if (name == "level") state_.level = num(), slices_dirty_ = true;
        else if (name.starts_with("slice-")) state_.slice[name[6] - 'x'] = std::max(0, static_cast<int>(num())), slices_dirty_ = true;
        else if (name == "show-slices") state_.show_slices = flag(), view_dirty_ = slices_dirty_ = true;
        else if (name == "shading") state_.shading = flag(), view_dirty_ = true;
        // Numbers with a range were checked against setting_ranges.hpp when the script was read.
        else if (name == "step") state_.step = num(), view_dirty_ = true;
        else if (name == "exposure") state_.auto_exposure = false, state_.exposure = num(), view_dirty_ = true;
        else if (name == "threshold") s.threshold = num();
        else if (name == "use-prior") s.use_prior = flag();
        else if (name == "prior-intensity") s.prior_intensity = num();
        else if (name == "prior-sigma") s.prior_sigma = num();
        else if (name == "iterations") s.iterations = static_cast<int>(num());
        else if (name == "raise-opacity") s.raise_opacity = flag();
        else if (name == "progressive") progressive_ = flag();
        else if (name == "show-clusters") state_.clusters.active = flag(), apply_clusters();
        else if (name == "show-attention") state_.attention.show = flag();
        else if (name == "som-u-matrix") state_.clusters.over_u_matrix = flag();
        else if (name == "rules-axis") set_axis(state_.rules, std::clamp(static_cast<int>(num()), 0, 2)), slices_dirty_ = true;
        else if (name == "rules-k") state_.rules.k = num(), state_.rules.active = true, apply_rules_view();
        else if (name == "rules-context") state_.rules.context = num(), apply_rules_view();
        else if (name == "rules-brush") state_.rules.brush = num();
        else if (name == "rules-seed") state_.rules.seed = static_cast<int>(num());
        else if (name == "show-rules") state_.rules.active = flag(), apply_rules_view();
        else if (name == "overview-alpha" || name == "overview-beta") {
            ClusterView& cv = state_.clusters;
            set_overview(cv, name == "overview-alpha" ? num() : cv.alpha, name == "overview-beta" ? num() : cv.beta);
            apply_clusters();
        }
        else if (name == "target") {
            if (!x.is_string()) throw UsageError(a.where + ": \"target\" takes int, gmag, occ-int or occ-gmag");
            const auto it = std::find(std::begin(kAutoTfTargets), std::end(kAutoTfTargets), x.get<std::string>());
            if (it == std::end(kAutoTfTargets)) throw UsageError(a.where + ": \"target\" takes int, gmag, occ-int or occ-gmag");
            s.target = static_cast<int>(it - std::begin(kAutoTfTargets));
        }
    } else if (a.kind == "run") {
        Requests r;
        (v == "compare" ? r.run_comparison : r.run_auto_tf) = true;
        handle(r);
    } else if (a.kind == "use-variant") {
        if (!comparison_) throw UsageError(a.where + ": \"use-variant\" needs a finished comparison (run \"compare\", wait \"auto-tf\")");
        Requests r;
        r.use_variant = v.get<std::string>();
        handle(r);
    } else if (a.kind == "export-tf") {
        // As the panel's button does: the section's format and file, then the same request.
        TfExportSettings& e = state_.tf_export;
        const auto format = parse_tf_export_format(v["format"].get<std::string>());  // checked when the script was read
        e.format = static_cast<int>(std::find(std::begin(kTfExportFormats), std::end(kTfExportFormats), *format) - std::begin(kTfExportFormats));
        e.path = v["path"].get<std::string>();
        e.path_edited = true;
        Requests r;
        r.export_tf = Requests::ExportTf{format_of(e), e.path};
        handle(r);
        if (v.value("wait", true)) waiting_for_ = "export";
    } else if (a.kind == "cancel") {
        if (v == "export") {
            Requests r;
            r.cancel_export = true;
            handle(r);
        } else if (job_) {
            job_->cancel();
        }
    } else if (a.kind == "wait") {
        waiting_for_ = v.get<std::string>();
    } else if (a.kind == "frames") {
        frames_left_ = v.get<int>();
    } else if (a.kind == "resize") {
        const int w = v[0].get<int>(), h = v[1].get<int>();
        if (w == 0 || h == 0) glfwIconifyWindow(window_);
        else {
            glfwRestoreWindow(window_);
            glfwSetWindowSize(window_, w, h);
        }
        frames_left_ = 3;  // let the window system answer
    } else if (a.kind == "screenshot") {
        pending_screenshot_ = v.get<std::string>();
        waiting_for_ = "render";
    } else if (a.kind == "expect") {
        bool ok = true;
        std::string what;
        if (v.contains("status")) {
            ok = state_.status.find(v["status"].get<std::string>()) != std::string::npos;
            what = "status containing \"" + v["status"].get<std::string>() + "\"";
        } else {
            ok = state_.status_is_error == v["error"].get<bool>();
            what = v["error"].get<bool>() ? "an error" : "no error";
        }
        if (!ok) {
            ++failures_;
            std::fprintf(stderr, "vistf-viewer: %s: expected %s; the status is \"%s\"\n", a.where.c_str(), what.c_str(), state_.status.c_str());
        }
    } else if (a.kind == "close") {
        glfwSetWindowShouldClose(window_, GLFW_TRUE);
    }
}

void App::step_script() {
    if (open_failed_) {  // nothing to run the script on, nor to take a picture of
        glfwSetWindowShouldClose(window_, GLFW_TRUE);
        return;
    }
    if (frames_left_ > 0) {
        --frames_left_;
        return;
    }
    if (waiting_for_) {
        if (*waiting_for_ == "auto-tf" && (job_running() || job_)) return;
        if (*waiting_for_ == "rules" && rules_job_) return;
        if (*waiting_for_ == "clusters" && cluster_job_) return;
        if (*waiting_for_ == "export" && export_job_) return;
        if (*waiting_for_ == "render" && !up_to_date()) return;
        waiting_for_.reset();
        if (pending_screenshot_) return;  // taken by this frame
    }
    if (next_action_ < script_.size()) {
        const Action& a = script_[next_action_++];
        try {
            run_action(a);
        } catch (const std::exception& e) {
            ++failures_;
            std::fprintf(stderr, "vistf-viewer: %s: %s\n", a.where.c_str(), e.what());
        }
    } else if (options_.screenshot && !pending_screenshot_) {
        pending_screenshot_ = *options_.screenshot;
        options_.screenshot.reset();
        waiting_for_ = "render";
    } else if (!pending_screenshot_) {
        glfwSetWindowShouldClose(window_, GLFW_TRUE);
    }
}

}  // namespace vistf::viewer
