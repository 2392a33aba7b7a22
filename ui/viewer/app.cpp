#include "ui/viewer/app.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <memory>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>

#include "compute/attention/image_files.hpp"
#include "compute/autotf/diagnostics.hpp"
#include "engine/gpu/context.hpp"
#include "engine/render/image_io.hpp"
#include "engine/util/atomic_file.hpp"
#include "compute/cluster/overview.hpp"
#include "compute/cluster/structures.hpp"
#include "compute/rules/rule_tf.hpp"
#include "engine/tf/presets.hpp"
#include "engine/util/errors.hpp"
#include "ui/viewer/auto_tf_job.hpp"
#include "ui/viewer/camera_control.hpp"
#include "ui/viewer/panels.hpp"
#include "ui/viewer/presenter.hpp"
#include "ui/viewer/scene.hpp"
#include "ui/viewer/script.hpp"
#include "ui/viewer/slice_fit.hpp"
#include "ui/viewer/worker_job.hpp"

namespace vistf::viewer {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// The camera stops "moving" this long after its last change: then the full frame is drawn.
constexpr double kSettleSeconds = 0.2;

struct Glfw {
    Glfw() {
        glfwSetErrorCallback([](int code, const char* what) { std::fprintf(stderr, "vistf-viewer: GLFW error %d: %s\n", code, what); });
        if (!glfwInit()) throw DeviceError("cannot start GLFW: is there a display? (DISPLAY, or run under xvfb-run)");
    }
    ~Glfw() { glfwTerminate(); }
};

struct ImGuiContextGuard {
    ImGuiContextGuard() {
        IMGUI_CHECKVERSION();
        ImGui::CreateContext();
        ImGui::GetIO().IniFilename = nullptr;  // the layout is fixed; write nothing beside the user's files
        ImGui::StyleColorsDark();
    }
    ~ImGuiContextGuard() { ImGui::DestroyContext(); }
};

struct GlfwBackendGuard {
    explicit GlfwBackendGuard(GLFWwindow* w) {
        if (!ImGui_ImplGlfw_InitForVulkan(w, true)) throw DeviceError("Dear ImGui's GLFW backend failed to start");
    }
    ~GlfwBackendGuard() { ImGui_ImplGlfw_Shutdown(); }
};

/// The view rectangles for a window of `w` x `h`.
struct Layout {
    Rect view;
    std::array<Rect, 3> slices;  // axial, coronal, sagittal, left to right
    bool show_slices = false;
};

Layout layout_for(int w, int h, bool slices) {
    Layout l;
    const int x0 = kPanelWidth, width = std::max(w - x0, 0);
    const int strip = slices ? std::min(width / 3, h / 3) : 0;
    l.view = {x0, 0, width, std::max(h - strip, 0)};
    l.show_slices = slices && strip > 0;
    for (int i = 0; i < 3; ++i) l.slices[i] = {x0 + i * (width / 3), h - strip, width / 3, strip};
    return l;
}

Pixels crop(const Pixels& p, int x, int y, const Rect& clip, int& out_x, int& out_y) {
    const int x0 = std::max(x, clip.x), y0 = std::max(y, clip.y);
    const int x1 = std::min(x + static_cast<int>(p.width), clip.x + clip.width), y1 = std::min(y + static_cast<int>(p.height), clip.y + clip.height);
    Pixels out;
    out_x = x0;
    out_y = y0;
    if (x1 <= x0 || y1 <= y0) return out;
    out.width = static_cast<std::uint32_t>(x1 - x0);
    out.height = static_cast<std::uint32_t>(y1 - y0);
    out.rgba.resize(std::size_t{out.width} * out.height * 4);
    for (std::uint32_t r = 0; r < out.height; ++r)
        std::copy_n(p.rgba.data() + ((std::size_t(r) + (y0 - y)) * p.width + (x0 - x)) * 4, out.width * 4, out.rgba.data() + std::size_t(r) * out.width * 4);
    return out;
}

class App {
public:
    explicit App(const ViewerOptions& o);
    int run();

private:
    void frame();
    void step_script();
    void run_action(const Action& a);
    void handle(const Requests& r);
    void handle_mouse(const Layout& l);
    void apply_drag(const std::string& button, double dx, double dy, double view_height);
    void open(const std::string& path);
    /// `from_editor`: the TF tab's editor made it (it keeps its widgets); otherwise the
    /// editor starts over from what `tf` was made of.
    void set_tf(const TransferFunction& tf, const std::string& what, bool from_editor = false);
    /// Runs f; what it throws goes to the status line (after `context`): how every action of
    /// the window reports its errors.
    template <class F>
    void showing_errors(F&& f, const std::string& context = "") {
        try {
            f();
        } catch (const std::exception& e) {
            set_status(context + e.what(), true);
        }
    }
    /// The preset `name`, fitted to the open volume (HU, foreground percentiles) when there is one.
    void apply_preset(const std::string& name);
    /// The editor's canvas picture at the size the panel asked for.
    Pixels tf_canvas();
    /// Opens a clustering session and the volume it was made on.
    void open_session(const std::string& path);
    /// The 3-D view shows the shown clusters (or the TF, when they are off).
    void apply_clusters();
    /// A weight edit or a structure saved: the session changes and is written back.
    void edit_clusters(const std::optional<Requests::ClusterWeight>& weight, const std::optional<std::string>& save_as);
    void collect_cluster_edit();
    /// Renamed or recoloured structures: the session is written back.
    void save_structures();
    /// The attention tab's analysis on its image, or on the 3-D view as it is now.
    void run_attention();
    /// Learns rules from the painted slices (or, with a template, loads them) and applies
    /// them to the volume, on a worker thread.
    void start_rules(const std::optional<std::string>& template_path);
    void collect_rules();
    /// The 3-D view's opacity enhanced by what the rules found (or plain again).
    void apply_rules_view();
    /// The brush at window point (x, y): paints on the rules axis's slice view if it is there.
    bool paint_at(double x, double y);
    /// Stops work that reads the open volume (before another replaces it).
    void stop_jobs() {
        job_.reset();
        rules_job_.reset();
        cluster_job_.reset();
    }
    /// At close: stops the jobs and says, for each that was still running, whether the
    /// cancel ended it ("cancelled") or it had finished first.
    void stop_jobs_at_close();
    void set_status(const std::string& s, bool error) {
        state_.status = s;
        state_.status_is_error = error;
        if (error) std::fprintf(stderr, "vistf-viewer: %s\n", s.c_str());
    }
    void camera_changed() {
        view_dirty_ = true;
        last_motion_ = Clock::now();
    }
    void collect_job();
    void reset_slices();
    bool up_to_date() const { return !view_dirty_ && !coarse_shown_ && !slices_dirty_; }
    bool job_running() const { return job_ && !job_->finished(); }

    ViewerOptions options_;
    std::vector<Action> script_;  // loaded before any window: a typo fails at once
    Glfw glfw_;
    GLFWwindow* window_ = nullptr;
    std::unique_ptr<gpu::Context> ctx_;
    ImGuiContextGuard imgui_;
    std::unique_ptr<GlfwBackendGuard> glfw_backend_;
    std::unique_ptr<Presenter> presenter_;
    std::unique_ptr<Scene> scene_;
    ViewerState state_;
    std::unique_ptr<AutoTfJob> job_;
    // What a rules job leaves: the rules learned (or loaded) and what they find.
    struct RulesOutcome {
        std::optional<LearnResult> learned;
        std::optional<RuleTemplate> loaded;
        std::optional<ApplyResult> applied;
    };
    std::unique_ptr<WorkerJob> rules_job_;
    struct ClusterEdit {
        ClusterSession session;  // the copy the worker edits
        std::string session_path;  // the file it belongs to: written back only while it is open
        StructureOutcome outcome;
        std::string what;
    };
    std::unique_ptr<WorkerJob> cluster_job_;
    std::shared_ptr<ClusterEdit> cluster_edit_;
    std::shared_ptr<RulesOutcome> rules_outcome_;
    std::vector<double> last_js_;
    std::optional<Pixels> histogram_;
    Pixels histogram_scaled_;  // histogram_ at the size the panel shows it
    std::optional<AutoTfComparison> comparison_;  // the last six-variant comparison
    Pixels comparison_sheet_;
    Pixels attention_fitted_;  // the attention overlay at the 3-D view's size
    std::deque<std::string> dropped_;
    // Script.
    std::size_t next_action_ = 0;
    std::optional<std::string> waiting_for_;
    std::optional<std::string> pending_screenshot_;
    int frames_left_ = 0;
    int failures_ = 0;
    // What is on screen.
    Pixels view_pixels_;
    std::array<Pixels, 3> slice_pixels_;
    Layout shown_layout_;
    bool view_dirty_ = true, slices_dirty_ = true, coarse_shown_ = false;
    Clock::time_point last_motion_ = Clock::now() - std::chrono::seconds(1);
    int coarse_divisor_ = 4;
    double frame_ms_ = 0, render_ms_ = 0, render_ms_last_ = 0;
    // Coarse frames while the camera moves: always interactively; in scripts when they ask
    // (so that screenshots are deterministic by default).
    bool progressive_ = false;
    // Driven by a script or --screenshot (which ends the run once the shot is written), not
    // by the user: fixed once, as step_script() consumes options_.screenshot.
    bool scripted_ = false;
    Clock::time_point started_ = Clock::now();
    nlohmann::json frame_log_ = nlohmann::json::array();
};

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
    if (o.open) dropped_.push_back(*o.open);  // opened like a dropped file, errors shown the same way
}

void App::open_session(const std::string& path) {
    ClusterSession session = load_session(path);
    if (!scene_->has_volume() || scene_->path() != session.input) {
        open(session.input);
        if (!scene_->has_volume() || scene_->path() != session.input) return;  // its error is in the status
    }
    if (scene_->volume().dims != session.dims) throw InputError(session.input + ": its grid differs from the one " + path + " was made on");
    if (state_.clusters.path != path) {  // an edit of the session open before is of no use now
        cluster_job_.reset();
        cluster_edit_.reset();
    }
    begin_clusters(state_.clusters, std::move(session), path);
    apply_clusters();
    state_.force_open_panel = "clusters";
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
        if (cluster_job_) throw UsageError("a weight edit is still running");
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
        auto edit = std::make_shared<ClusterEdit>();
        edit->session = *cv.session;
        edit->session_path = cv.path;
        edit->what = what;
        const gpu::Context* ctx = ctx_.get();
        const Volume* volume = &scene_->volume();
        cluster_job_ = std::make_unique<WorkerJob>([ctx, volume, edit, r](const Progress& progress) {
            edit->outcome = apply_structures(*ctx, *volume, edit->session, r, progress);
        });
        cluster_edit_ = edit;
        set_status(weight ? "weighting cluster " + std::to_string(weight->cluster + 1) : "saving structure \"" + *save_as + "\"", false);
    });
}

void App::collect_cluster_edit() {
    const std::optional<std::string> done = take_finished(cluster_job_);
    if (!done) return;
    const std::string& error = *done;
    const std::shared_ptr<ClusterEdit> edit = std::move(cluster_edit_);
    ClusterView& cv = state_.clusters;
    if (!error.empty() || !edit || !cv.session) {
        set_status(error.empty() ? "the clustering session was closed" : error, error != "cancelled");
        return;
    }
    if (edit->session_path != cv.path) {  // another session opened meanwhile: never write this into its file
        set_status("dropped an edit of " + edit->session_path + ": " + cv.path + " is open now", false);
        return;
    }
    showing_errors([&] {
        cv.session = std::move(edit->session);
        if (edit->outcome.session_changed) save_session(cv.path, *cv.session);
        std::string what = edit->what;
        if (what.ends_with("moved ")) what += std::to_string(edit->outcome.moved_voxels) + " voxels; ";
        apply_clusters();
        set_status(what + "wrote " + cv.path, false);
    });
}

void App::save_structures() {
    ClusterView& cv = state_.clusters;
    showing_errors([&] {
        if (!cv.session) throw UsageError("open a clustering session first");
        save_session(cv.path, *cv.session);
        set_status("wrote " + cv.path, false);
    });
}

void App::run_attention() {
    AttentionView& av = state_.attention;
    showing_errors([&] {
        if (av.fixation_files.empty()) throw UsageError("attention: add the fixation files first");
        attention::RgbImage stimulus;
        std::string name = av.stimulus;
        if (!av.image_path.empty()) {
            stimulus = attention::read_rgb_image(av.image_path);
            if (name.empty()) name = std::filesystem::path(av.image_path).filename().string();
        } else {
            if (view_pixels_.width == 0) throw UsageError("attention: no image given and no 3-D view to take as the stimulus");
            stimulus = rgb_of(view_pixels_);
        }
        analyse(av, stimulus, name);
        attention_fitted_ = {};
        set_status("attention: " + attention_summary(av), false);
    }, "attention: ");
}

void App::start_rules(const std::optional<std::string>& template_path) {
    RulesView& rv = state_.rules;
    showing_errors([&] {
        if (!scene_->has_volume()) throw UsageError("rules: open a volume first");
        if (rules_job_ && !rules_job_->finished()) return;
        auto out = std::make_shared<RulesOutcome>();
        const Volume* volume = &scene_->volume();
        const gpu::Context* ctx = ctx_.get();
        if (template_path) {
            out->loaded = load_rule_template(*template_path);
            std::optional<SliceLabels> labels;
            if (!rv.slices.empty()) labels = painted_labels(rv);  // the thesis's threshold reads them
            rules_job_ = std::make_unique<WorkerJob>([ctx, volume, labels, out](const Progress& progress) {
                out->applied = apply_rules(*ctx, *volume, *out->loaded, labels ? &*labels : nullptr, nullptr, RuleApplyParams{}, progress);
            });
            set_status("rules: applying " + *template_path, false);
        } else {
            const SliceLabels labels = painted_labels(rv);
            RuleLearnParams p;
            p.ga.seed = static_cast<std::uint64_t>(rv.seed);
            validate(p.ga);
            rules_job_ = std::make_unique<WorkerJob>([ctx, volume, labels, p, out](const Progress& progress) {
                LearnApplyResult r = learn_and_apply_rules(*ctx, *volume, labels, p, RuleApplyParams{}, progress);
                out->learned = std::move(r.learned);
                out->applied = std::move(r.applied);
            });
            set_status("rules: learning from " + std::to_string(labels.slices.size()) + " slices", false);
        }
        rules_outcome_ = out;
    });
}

void App::collect_rules() {
    const std::optional<std::string> done = take_finished(rules_job_);
    if (!done) return;
    const std::string& error = *done;
    const std::shared_ptr<RulesOutcome> out = std::move(rules_outcome_);
    if (!error.empty() || !out || !out->applied) {
        set_status("rules: " + (error.empty() ? std::string("nothing came back") : error), error != "cancelled");
        return;
    }
    RulesView& rv = state_.rules;
    if (out->learned) {
        rv.rules = out->learned->rules;
        rv.rules->provenance["source"] = scene_->path();
        rv.fitness_curve = out->learned->ga.fitness_curve;
        rv.learning_dice = out->learned->learning_dice;
    } else {
        rv.rules = out->loaded;
        rv.fitness_curve.clear();
    }
    set_found(rv, std::move(out->applied->refinement.refined));
    rv.active = true;
    apply_rules_view();
    char msg[200];
    std::snprintf(msg, sizeof msg, "rules: %zu rules (fitness %.3f) find %zu voxels; k %.2f", rv.rules->rules.size(), rv.rules->fitness, rv.found_voxels, rv.k);
    set_status(msg, false);
}

void App::apply_rules_view() {
    const RulesView& rv = state_.rules;
    if (rv.active && !rv.found.empty() && rv.found.size() == scene_->volume().voxel_count()) scene_->set_opacity_multiplier(enhancement(rv));
    else if (scene_->has_opacity_multiplier()) scene_->set_opacity_multiplier(std::nullopt);
    view_dirty_ = true;
}

bool App::paint_at(double x, double y) {
    RulesView& rv = state_.rules;
    const Layout& l = shown_layout_;
    if (!scene_->has_volume() || !l.show_slices) return false;
    const Rect& r = l.slices[static_cast<std::size_t>(2 - rv.axis)];  // axial, coronal, sagittal from the left
    if (!r.contains(x, y)) return false;
    const Volume& v = scene_->volume();
    const SliceFit f = slice_fit(v.dims, v.spacing, rv.axis, static_cast<std::uint32_t>(std::max(r.width - 2, 1)), static_cast<std::uint32_t>(std::max(r.height - 2, 1)));
    const auto at = voxel_at(f, x - (r.x + 1), y - (r.y + 1));
    if (!at) return false;
    paint(rv, static_cast<std::size_t>(std::max(state_.slice[rv.axis], 0)), (*at)[0], (*at)[1]);
    slices_dirty_ = true;
    return true;
}

void App::open(const std::string& path) {
    showing_errors([&] {
        if (path.ends_with(".json") && is_cluster_session(path)) {
            open_session(path);
            return;
        }
        if (path.ends_with(".json")) {  // a TF; the volume it was made for comes along
            TransferFunction tf = load_transfer_function(path);
            if (tf.provenance.contains("input") && tf.provenance["input"].is_string()) {
                const std::string input = tf.provenance["input"].get<std::string>();
                if (!scene_->has_volume() || scene_->path() != input) open(input);
            }
            set_tf(tf, path);
            state_.tf_path = path;
            return;
        }
        stop_jobs();  // they read the volume open now
        scene_->open(path);
        begin_rules(state_.rules, scene_->volume().dims);
        if (state_.clusters.session && state_.clusters.session->input != path) state_.clusters = ClusterView{};  // made on another volume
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

Pixels App::tf_canvas() {
    const Rect& r = state_.tf_canvas;
    CanvasHistogram h;
    if (scene_->has_volume()) {
        h.log_counts = scene_->log_igm();
        h.ni = Scene::kIgmBins[0];
        h.ng = Scene::kIgmBins[1];
        // Canvas x is the TF's intensity domain; the histogram spans the volume's range.
        const ValueRange range = scene_->render_data().range;
        if (const auto& d = scene_->tf().intensity_domain; d && range.max > range.min) {
            h.scale = ((*d)[1] - (*d)[0]) / (range.max - range.min);
            h.offset = ((*d)[0] - range.min) / (range.max - range.min);
        }
    }
    return canvas_image(state_.editor, scene_->tf(), h, static_cast<std::uint32_t>(r.width), static_cast<std::uint32_t>(r.height));
}

void App::collect_job() {
    if (!job_ || !job_->finished()) return;
    if (auto c = job_->take_comparison()) {
        comparison_ = std::move(*c);
        comparison_sheet_ = Pixels{comparison_->sheet.width, comparison_->sheet.height, comparison_->sheet.to_rgba8()};
        for (auto& v : comparison_->variants) v.tf.provenance["input"] = scene_->path();
        set_status("compared the six variants (int, gmag, occ-int / occ-gmag, prop-int, prop-gmag)", false);
    } else if (auto r = job_->take_result()) {
        last_js_ = r->js_divergence();
        r->tf.provenance["input"] = scene_->path();
        const AutoTfDiagnostics d = auto_tf_diagnostics(*r);
        histogram_ = Pixels{d.histogram.width, d.histogram.height, d.histogram.to_rgba8()};
        histogram_scaled_ = {};
        char msg[160];
        if (last_js_.empty()) std::snprintf(msg, sizeof msg, "auto TF done");
        else
            std::snprintf(msg, sizeof msg, "auto TF done: D_JS %.4f -> %.4f (opacity scale %.2f)", last_js_.front(), r->js_divergence_shown(),
                          r->level ? r->level->scale : 1.0);
        set_tf(r->tf, "auto TF");
        set_status(msg, false);
    } else {
        set_status("auto TF: " + job_->error(), job_->error() != "cancelled");
    }
    job_.reset();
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
    if (r.cancel_rules && rules_job_) rules_job_->cancel();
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
    if (r.load_tf) {
        showing_errors([&] {
            set_tf(load_transfer_function(*r.load_tf), *r.load_tf);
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
    if (r.cancel_auto_tf && job_) job_->cancel();
    if (r.use_variant && comparison_) {
        for (const auto& v : comparison_->variants)
            if (v.target == *r.use_variant) set_tf(v.tf, "auto TF (" + v.target + ")");
    }
    if ((r.run_auto_tf || r.run_comparison) && !job_running()) {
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
            p.color.ncut.seed = 0;
            showing_errors([&] {
                validate(p);
                job_ = std::make_unique<AutoTfJob>(*ctx_, scene_->shared_render_data(), p, r.run_comparison, 192, scene_->frame());
                set_status(r.run_comparison ? "comparing the six variants" : "auto TF running", false);
            });
        }
    }
}

void App::apply_drag(const std::string& button, double dx, double dy, double view_height) {
    if (button == "left") orbit(state_.camera, dx, dy);
    else if (button == "right") zoom(state_.camera, -dy / 40.0);
    else pan(state_.camera, dx, dy, view_height);
    camera_changed();
}

void App::handle_mouse(const Layout& l) {
    ImGuiIO& io = ImGui::GetIO();
    if (io.WantCaptureMouse) return;
    if (state_.rules_tab_open && io.MouseDown[0]) {
        RulesView& rv = state_.rules;
        const bool erase = rv.erase;
        rv.erase = erase || io.KeyShift;
        paint_at(io.MousePos.x, io.MousePos.y);
        rv.erase = erase;
    }
    if (!l.view.contains(io.MousePos.x, io.MousePos.y)) return;
    const double dx = io.MouseDelta.x, dy = io.MouseDelta.y;
    if (io.MouseWheel != 0) {
        zoom(state_.camera, io.MouseWheel);
        camera_changed();
    }
    if (dx == 0 && dy == 0) return;
    if (io.MouseDown[0] && io.KeyShift) apply_drag("middle", dx, dy, l.view.height);
    else if (io.MouseDown[0]) apply_drag("left", dx, dy, l.view.height);
    else if (io.MouseDown[1]) apply_drag("right", dx, dy, l.view.height);
    else if (io.MouseDown[2]) apply_drag("middle", dx, dy, l.view.height);
}

void App::run_action(const Action& a) {
    const auto& v = a.arg;
    if (a.kind == "open") open(v.get<std::string>());
    else if (a.kind == "tf") {
        showing_errors([&] {
            const std::string name = v.get<std::string>();
            if (scene_->has_volume()) set_tf(load_tf_for(name, scene_->volume()), name);
            else set_tf(load_tf_or_preset(name), name);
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
    } else if (a.kind == "cancel") {
        if (job_) job_->cancel();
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
    if (frames_left_ > 0) {
        --frames_left_;
        return;
    }
    if (waiting_for_) {
        if (*waiting_for_ == "auto-tf" && (job_running() || job_)) return;
        if (*waiting_for_ == "rules" && rules_job_) return;
        if (*waiting_for_ == "clusters" && cluster_job_) return;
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

void App::frame() {
    const auto start = Clock::now();
    while (!dropped_.empty()) {
        const std::string p = dropped_.front();
        dropped_.pop_front();
        open(p);
    }
    collect_job();
    collect_rules();
    collect_cluster_edit();
    ImGui_ImplGlfw_NewFrame();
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
    facts.job = job_.get();
    facts.rules_job = rules_job_.get();
    facts.cluster_job = cluster_job_.get();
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
    draw_panels(state_, req, facts, h);
    ImGui::Render();
    handle(req);

    // The 3-D view: coarse while the camera moves, full once it has settled.
    const char* drawn = "ui";  // what this frame rendered, for the frame log
    int divisor_used = 0;
    if (scene_->has_volume() && l.view.width > 0 && l.view.height > 0) {
        scene_->settings.shading = state_.shading;
        scene_->settings.step = state_.step;
        scene_->settings.exposure = state_.auto_exposure ? 0 : state_.exposure;
        const bool moving = progressive_ && seconds_since(last_motion_) < kSettleSeconds;
        if (view_dirty_ || (coarse_shown_ && !moving)) {
            const auto t = Clock::now();
            const int divisor = moving ? coarse_divisor_ : 1;
            try {
                view_pixels_ = scene_->render(state_.camera, static_cast<std::uint32_t>(l.view.width), static_cast<std::uint32_t>(l.view.height), divisor);
            } catch (const std::exception& e) {
                set_status(std::string("render: ") + e.what(), true);
                view_pixels_ = {};
            }
            const double ms = 1000 * seconds_since(t);
            render_ms_last_ = ms;
            if (moving) {  // keep coarse frames near 30 per second
                if (ms > 33 && coarse_divisor_ < 8) ++coarse_divisor_;
                else if (ms < 10 && coarse_divisor_ > 2) --coarse_divisor_;
            } else {
                render_ms_ = ms;
            }
            coarse_shown_ = moving;
            view_dirty_ = false;
            drawn = moving ? "coarse" : "full";
            divisor_used = divisor;
        }
    } else {
        view_pixels_ = {};
        view_dirty_ = coarse_shown_ = false;
    }
    if (slices_dirty_ && l.show_slices) {
        const SliceAxis axes[] = {SliceAxis::axial, SliceAxis::coronal, SliceAxis::sagittal};
        for (int i = 0; i < 3; ++i) {
            const int axis = static_cast<int>(axes[i]);
            const auto k = static_cast<std::size_t>(std::max(state_.slice[axis], 0));
            const auto sw = static_cast<std::uint32_t>(std::max(l.slices[i].width - 2, 1)), sh = static_cast<std::uint32_t>(std::max(l.slices[i].height - 2, 1));
            slice_pixels_[i] = scene_->slice(axes[i], k, state_.window, state_.level, sw, sh);
            if (axis == state_.rules.axis && !state_.rules.slices.empty())
                tint_painted(slice_pixels_[i], slice_fit(scene_->volume().dims, scene_->volume().spacing, axis, sw, sh), state_.rules, k);
        }
    }
    slices_dirty_ = false;

    if (presenter_->begin_frame()) {
        const AttentionView& av = state_.attention;
        if (av.show && av.result && av.overlay.width > 0 && l.view.width > 0 && l.view.height > 0) {
            if (attention_fitted_.width != static_cast<std::uint32_t>(l.view.width) || attention_fitted_.height != static_cast<std::uint32_t>(l.view.height))
                attention_fitted_ = fit_into(av.overlay, static_cast<std::uint32_t>(l.view.width), static_cast<std::uint32_t>(l.view.height));
            presenter_->blit(attention_fitted_, l.view.x, l.view.y, Layer::under);
        } else {
            presenter_->blit(view_pixels_, l.view.x, l.view.y, Layer::under);
        }
        if (l.show_slices)
            for (int i = 0; i < 3; ++i) presenter_->blit(slice_pixels_[i], l.slices[i].x + 1, l.slices[i].y + 1, Layer::under);
        if (histogram_ && state_.histogram_image.width > 0) {
            const Rect& r = state_.histogram_image;
            // Scaled once per size, not every frame.
            if (histogram_scaled_.width != static_cast<std::uint32_t>(r.width) || histogram_scaled_.height != static_cast<std::uint32_t>(r.height))
                histogram_scaled_ = resize_nearest(*histogram_, static_cast<std::uint32_t>(r.width), static_cast<std::uint32_t>(r.height));
            int x = 0, y = 0;
            const Pixels visible = crop(histogram_scaled_, r.x, r.y, state_.panel_clip, x, y);
            presenter_->blit(visible, x, y, Layer::over);
        }
        if (state_.comparison_image.width > 0 && comparison_) {
            const Rect& r = state_.comparison_image;
            int x = 0, y = 0;
            const Pixels sheet = resize_nearest(comparison_sheet_, static_cast<std::uint32_t>(r.width), static_cast<std::uint32_t>(r.height));
            const Pixels visible = crop(sheet, r.x, r.y, state_.panel_clip, x, y);
            presenter_->blit(visible, x, y, Layer::over);
        }
        if (state_.som_image.width > 0 && state_.clusters.session) {
            const Rect& r = state_.som_image;
            int x = 0, y = 0;
            const Pixels som = resize_nearest(som_picture(state_.clusters, 1), static_cast<std::uint32_t>(r.width), static_cast<std::uint32_t>(r.height));
            const Pixels visible = crop(som, r.x, r.y, state_.panel_clip, x, y);  // sets x, y: before the blit reads them
            presenter_->blit(visible, x, y, Layer::over);
        }
        if (state_.tf_canvas.width > 0 && state_.tf_canvas.height > 0) {
            int x = 0, y = 0;
            const Pixels visible = crop(tf_canvas(), state_.tf_canvas.x, state_.tf_canvas.y, state_.panel_clip, x, y);
            presenter_->blit(visible, x, y, Layer::over);
        }
        const bool shoot = pending_screenshot_ && !waiting_for_;
        Pixels shot;
        presenter_->end_frame(ImGui::GetDrawData(), shoot ? &shot : nullptr);
        if (shoot) {
            try {
                write_png(*pending_screenshot_, shot.width, shot.height, shot.rgba);
                std::fprintf(stderr, "vistf-viewer: wrote %s (%ux%u)\n", pending_screenshot_->c_str(), shot.width, shot.height);
            } catch (const std::exception& e) {
                ++failures_;
                std::fprintf(stderr, "vistf-viewer: %s\n", e.what());
            }
            pending_screenshot_.reset();
        }
    } else if (pending_screenshot_ && !waiting_for_) {
        ++failures_;
        std::fprintf(stderr, "vistf-viewer: cannot take a screenshot of a minimised window\n");
        pending_screenshot_.reset();
    }
    frame_ms_ = 1000 * seconds_since(start);
    if (options_.frame_log)
        frame_log_.push_back({{"t_s", std::chrono::duration<double>(start - started_).count()}, {"ms", frame_ms_}, {"kind", drawn},
                              {"divisor", divisor_used}, {"render_ms", drawn == std::string("ui") ? 0.0 : render_ms_last_}});
}

void App::stop_jobs_at_close() {
    const auto say = [](const char* what, const std::string& error) {
        std::fprintf(stderr, "vistf-viewer: closing: %s %s\n", what, error == "cancelled" ? "cancelled" : error.empty() ? "had finished" : error.c_str());
    };
    if (job_ && !job_->finished()) {
        job_->stop();
        say("auto TF", job_->error());
    }
    for (const auto& [job, what] : {std::pair{&rules_job_, "rules"}, std::pair{&cluster_job_, "cluster edit"}}) {
        if (*job && !(*job)->finished()) {
            (*job)->stop();
            say(what, (*job)->error());
        }
    }
    stop_jobs();
}

int App::run() {
    while (!glfwWindowShouldClose(window_)) {
        // Idle without a script: sleep until input, but wake for work in progress.
        const bool busy = view_dirty_ || coarse_shown_ || slices_dirty_ || job_ || rules_job_ || cluster_job_ || !dropped_.empty();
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
                                                                      {"frames", frame_log_}}.dump(1));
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
    if (failures_) {
        std::fprintf(stderr, "vistf-viewer: %d script action(s) failed\n", failures_);
        return 1;
    }
    return 0;
}

}  // namespace

int run_viewer(const ViewerOptions& options) {
    App app(options);
    return app.run();
}

}  // namespace vistf::viewer
