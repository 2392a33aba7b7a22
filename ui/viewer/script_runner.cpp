// Script actions: each one as the panel (script_requests.hpp) or the mouse would do it, and
// the script's pace (waits, frames, screenshots).
#include "ui/viewer/viewer_app.hpp"

#include <algorithm>

#include "ui/viewer/script_requests.hpp"

namespace vistf::viewer {

void App::run_action(const Action& a) {
    const auto& v = a.arg;
    // Whatever a panel could do arrives as the panel's Requests, carried out by handle().
    if (const auto r = requests_for(a, state_, {scene_->has_volume(), comparison_.has_value(), jobs_.cluster_edit != nullptr})) {
        handle(*r);
        if (a.kind == "attention") waiting_for_ = "attention";  // the next action sees its result
        if (a.kind == "export-tf" && v.value("wait", true)) waiting_for_ = "export";
        return;
    }
    if (a.kind == "drag") {  // as the mouse
        apply_drag(v.value("button", std::string("left")), v["dx"].get<double>(), v["dy"].get<double>(), shown_layout_.view.height);
    } else if (a.kind == "rules-click") {
        if (!paint_at(v[0].get<double>(), v[1].get<double>())) throw UsageError(a.where + ": (" + v[0].dump() + ", " + v[1].dump() + ") is not on the labelled slice's view");
    } else if (a.kind == "set") {  // "progressive", the one setting no panel has
        if (!v["value"].is_boolean()) throw UsageError(a.where + ": \"progressive\" takes true or false");
        progressive_ = v["value"].get<bool>();
    } else if (a.kind == "hover") {
        scripted_pointer_ = {v[0].get<float>(), v[1].get<float>()};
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
        if (*waiting_for_ == "auto-tf" && jobs_.auto_tf) return;
        if (*waiting_for_ == "rules" && jobs_.rules) return;
        if (*waiting_for_ == "clusters" && (jobs_.cluster_edit || jobs_.cluster_run)) return;
        if (*waiting_for_ == "export" && jobs_.tf_export) return;
        if (*waiting_for_ == "attention" && jobs_.attention) return;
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
