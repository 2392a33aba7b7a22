#include "ui/viewer/app.hpp"

#include "engine/util/atomic_file.hpp"
#include "engine/tf/presets.hpp"
#include "ui/viewer/viewer_app.hpp"

// The viewer's loop: start-up, one frame after another, and the exit code (see viewer_app.hpp
// for where the rest of App lives).
namespace vistf::viewer {

App::App(const ViewerOptions& o) : options_(o), script_(o.script ? load_script(*o.script) : std::vector<Action>{}) {
    progressive_ = !o.script;
    scripted_ = o.script || o.screenshot;
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    window_ = glfwCreateWindow(static_cast<int>(o.width), static_cast<int>(o.height), "vistf", nullptr, nullptr);
    if (!window_) throw DeviceError("cannot open a window (is there a display? run under xvfb-run for headless use)");
    if (!glfwVulkanSupported()) throw DeviceError("GLFW finds no Vulkan loader");
    glfwSetWindowUserPointer(window_, this);
    glfwSetDropCallback(window_, [](GLFWwindow* w, int n, const char** paths) {
        auto* app = static_cast<App*>(glfwGetWindowUserPointer(w));
        for (int i = 0; i < n; ++i) app->dropped_.emplace_back(paths[i]);
    });
    gpu::ContextOptions co;
    co.device_name = o.device;
    ctx_ = std::make_unique<gpu::Context>(gpu::with_environment(co));
    glfw_backend_ = std::make_unique<GlfwBackendGuard>(window_);
    presenter_ = std::make_unique<Presenter>(window_, ctx_->validation_enabled(), ctx_->device_name());
    scene_ = std::make_unique<Scene>(*ctx_);
    if (const auto tf = find_preset("mr-head")) {
        scene_->set_tf(*tf);
        state_.tf_label = "mr-head";
    }
    state_.open_series = o.series;  // the file tab's series field, as if typed there
    if (o.open) dropped_.push_back(*o.open);  // opened like a dropped file, errors shown the same way
}

void App::frame() {
    const auto start = Clock::now();
    while (!dropped_.empty()) {
        const std::string p = dropped_.front();
        dropped_.pop_front();
        state_.status_is_error = false;
        open(p);
        // Unattended (a script, --screenshot), a FILE on the command line that fails to open
        // fails the run: nobody is there to read the status line.
        if (scripted_ && options_.open && p == *options_.open && state_.status_is_error) open_failed_ = true;
    }
    collect_job();
    collect_rules();
    collect_cluster_edit();
    collect_clustering();
    collect_export();
    collect_attention();
    ImGui_ImplGlfw_NewFrame();
    if (scripted_pointer_) ImGui::GetIO().MousePos = ImVec2((*scripted_pointer_)[0], (*scripted_pointer_)[1]);  // over the window's own
    ImGui::NewFrame();
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    const Layout l = layout_for(w, h, state_.show_slices && scene_->has_volume());
    if (l.view.width != shown_layout_.view.width || l.view.height != shown_layout_.view.height) view_dirty_ = true;
    if (l.show_slices != shown_layout_.show_slices || l.slices[0].width != shown_layout_.slices[0].width) slices_dirty_ = true;
    shown_layout_ = l;
    handle_mouse(l);
    Requests req;
    PanelFacts facts;
    facts.scene = scene_.get();
    facts.auto_tf = status_of(jobs_.auto_tf.get());
    if (facts.auto_tf.running) facts.running_js = jobs_.auto_tf->log();
    facts.rules = status_of(jobs_.rules.get());
    facts.cluster_edit = status_of(jobs_.cluster_edit.get());
    facts.cluster_run = status_of(jobs_.cluster_run.get());
    facts.tf_export = status_of(jobs_.tf_export.get());
    facts.attention = status_of(jobs_.attention.get());
    facts.last_export = last_export_ && !last_export_owner_.stale_against(current_owner()) ? &*last_export_ : nullptr;  // never a stale table
    facts.last_js = last_js_;
    facts.has_histogram_image = histogram_.has_value();
    facts.histogram_width = histogram_ ? static_cast<int>(histogram_->width) : 0;
    facts.histogram_height = histogram_ ? static_cast<int>(histogram_->height) : 0;
    if (comparison_) {
        for (const auto& v : comparison_->variants) facts.variants.emplace_back(v.target, v.js_divergence_to_int_target);
        facts.comparison_width = static_cast<int>(comparison_sheet_.width);
        facts.comparison_height = static_cast<int>(comparison_sheet_.height);
    }
    facts.device = ctx_->device_name();
    facts.frame_ms = frame_ms_;
    facts.render_ms = render_ms_;
    facts.pictures = presenter_->picture_hooks();
    draw_panels(state_, req, facts, h);
    clipped_seen_.insert(state_.clipped.begin(), state_.clipped.end());
    ImGui::Render();
    handle(req);

    // The 3-D view: coarse while the camera moves, full once it has settled; then the slices.
    const char* drawn = "ui";  // what this frame rendered, for the frame log
    int divisor_used = 0;
    render_views(l, drawn, divisor_used);
    present(l);
    frame_ms_ = 1000 * seconds_since(start);
    if (options_.frame_log) {
        // The jobs at work at the end of this frame, and those started or ended since the last.
        nlohmann::json running = nlohmann::json::array(), started = nlohmann::json::array(), ended = nlohmann::json::array();
        const auto now = jobs_.all();
        for (std::size_t i = 0; i < now.size(); ++i) {
            if (now[i] && !now[i]->finished()) running.push_back(now[i]->what());
            const std::uint64_t id = now[i] ? now[i]->id() : 0;
            if (id == logged_jobs_[i].first) continue;
            if (logged_jobs_[i].first) ended.push_back(logged_jobs_[i].second);
            if (now[i]) started.push_back(now[i]->what());
            logged_jobs_[i] = {id, now[i] ? now[i]->what() : ""};
        }
        frame_log_.push_back({{"t_s", std::chrono::duration<double>(start - started_).count()}, {"ms", frame_ms_}, {"kind", drawn},
                              {"divisor", divisor_used}, {"render_ms", drawn == std::string("ui") ? 0.0 : render_ms_last_},
                              {"jobs", running}, {"started", started}, {"ended", ended}});
    }
}

void App::stop_jobs_at_close() {
    const auto say = [](const char* what, const std::string& error) {
        std::fprintf(stderr, "vistf-viewer: closing: %s %s\n", what, error == "cancelled" ? "cancelled" : error.empty() ? "had finished" : error.c_str());
    };
    for (AnyJob* job : jobs_.all())
        if (job && !job->finished()) {
            job->stop();
            say(job->what().c_str(), job->error());
        }
    if (jobs_.tf_export) drop_export("the viewer was closed");  // one finished but not yet collected writes nothing either
    stop_jobs();
}

int App::run() {
    while (!glfwWindowShouldClose(window_)) {
        // Idle without a script: sleep until input, but wake for work in progress.
        const bool busy = view_dirty_ || coarse_shown_ || slices_dirty_ || jobs_.any() || !dropped_.empty();
        if (scripted_) glfwPollEvents();
        else if (busy) glfwWaitEventsTimeout(0.05);
        else glfwWaitEventsTimeout(0.5);
        if (scripted_) step_script();
        frame();
    }
    stop_jobs_at_close();
    if (options_.frame_log) {
        try {
            write_file_atomically(*options_.frame_log, nlohmann::json{{"device", ctx_->device_name()},
                                                                      {"swapchain_images", presenter_->swapchain_images()},
                                                                      {"present_semaphores", presenter_->present_semaphores()},
                                                                      {"frames", frame_log_},
                                                                      {"clipped", clipped_seen_},
                                                                      {"tf_canvas", {state_.tf_canvas.x, state_.tf_canvas.y, state_.tf_canvas.width,
                                                                                     state_.tf_canvas.height}},
                                                                      {"exports", export_log_}}.dump(1));
        } catch (const std::exception& e) {
            std::fprintf(stderr, "vistf-viewer: %s\n", e.what());
            ++failures_;
        }
    }
    auto messages = presenter_->validation_messages();
    for (const auto& m : ctx_->validation_messages()) messages.push_back(m);
    if (!messages.empty()) {
        std::fprintf(stderr, "vistf-viewer: %zu Vulkan validation message(s)\n", messages.size());
        return 1;
    }
    if (open_failed_) return 3;  // bad input, as the CLI's
    if (failures_) {
        std::fprintf(stderr, "vistf-viewer: %d script action(s) failed\n", failures_);
        return 1;
    }
    return 0;
}

int run_viewer(const ViewerOptions& options) {
    App app(options);
    return app.run();
}

}  // namespace vistf::viewer
