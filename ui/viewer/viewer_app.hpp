#pragma once
// The viewer application, declared once for the files that define it (see App). Internal to
// vistf-viewer: nothing outside ui/viewer/ includes this.
#include <array>
#include <chrono>
#include <cstdio>
#include <deque>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <nlohmann/json.hpp>

#include "compute/autotf/diagnostics.hpp"
#include "compute/cluster/structures.hpp"
#include "compute/rules/rule_tf.hpp"
#include "engine/gpu/context.hpp"
#include "engine/util/errors.hpp"
#include "ui/viewer/app.hpp"
#include "ui/viewer/layout.hpp"
#include "ui/viewer/panels.hpp"
#include "ui/viewer/presenter.hpp"
#include "ui/viewer/scene.hpp"
#include "ui/viewer/script.hpp"
#include "ui/viewer/viewer_jobs.hpp"

namespace vistf::viewer {

using Clock = std::chrono::steady_clock;

inline double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// The camera stops "moving" this long after its last change: then the full frame is drawn.
inline constexpr double kSettleSeconds = 0.2;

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


/// The viewer's window and what it shows. One class over files by concern: app.cpp (the
/// loop, start and exit), controller.cpp (what requests do: open, TFs, jobs, attention;
/// controller_clusters.cpp, controller_rules.cpp and controller_export.cpp), script_runner.cpp (the script's
/// pace; its actions become Requests, script_requests.hpp) and views.cpp (the 3-D view,
/// slices, pictures, the mouse).
class App {
public:
    explicit App(const ViewerOptions& o);
    int run();

private:
    /// One frame: collects finished jobs, runs the panels, carries out their requests, draws.
    void frame();
    /// Renders the 3-D view (coarse or full) and the slices when they are out of date.
    void render_views(const Layout& l, const char*& drawn, int& divisor_used);
    /// Puts the views and the panels' pictures into the window, and a pending screenshot.
    void present(const Layout& l);
    void step_script();
    void run_action(const Action& a);
    void handle(const Requests& r);
    void handle_mouse(const Layout& l);
    void apply_drag(const std::string& button, double dx, double dy, double view_height);
    void open(const std::string& path);
    /// `from_editor`: the TF tab's editor made it (it keeps its widgets); otherwise the
    /// editor starts over from what `tf` was made of.
    void set_tf(const TransferFunction& tf, const std::string& what, bool from_editor = false);
    /// A TF file (vistf's, or another tool's: --tf's forms) or preset, for the open volume.
    TransferFunction read_tf(const std::string& path_or_name) const;
    /// read_tf, then set_tf; remembers the file it came from (tf_source_).
    void load_tf(const std::string& path_or_name);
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
    /// What `vistf render` warns of the TF `path_or_name` on the open volume, on stderr and in
    /// the status line.
    void warn_about_fit(const std::string& path_or_name, const TransferFunction& tf);
    /// The editor's canvas picture at the size the panel asked for.
    Pixels tf_canvas();
    /// Opens a clustering session and the volume it was made on.
    void open_session(const std::string& path);
    /// The 3-D view shows the shown clusters (or the TF, when they are off).
    void apply_clusters();
    /// A weight edit or a structure saved: the session changes and is written back.
    void edit_clusters(const std::optional<Requests::ClusterWeight>& weight, const std::optional<std::string>& save_as);
    void collect_cluster_edit();
    /// The clusters tab's clustering of the open volume, on a worker thread (controller_clusters.cpp);
    /// collect_clustering shows its session as if it had been opened, not saved yet.
    void start_clustering();
    void collect_clustering();
    /// Writes the session shown to `path` (SESSION.json and its sidecars); edits are written
    /// back there from then on.
    void save_session_as(const std::string& path);
    /// Renamed or recoloured structures: the session is written back.
    void save_structures();
    /// The attention tab's analysis on its image, or on the 3-D view as it is now, on a
    /// worker thread; collect_attention shows it.
    void run_attention();
    void collect_attention();
    /// Learns rules from the painted slices (or, with a template, loads them) and applies
    /// them to the volume, on a worker thread.
    void start_rules(const std::optional<std::string>& template_path);
    void collect_rules();
    /// The 3-D view's opacity enhanced by what the rules found (or plain again).
    void apply_rules_view();
    /// The brush at window point (x, y): paints on the rules axis's slice view if it is there.
    bool paint_at(double x, double y);
    /// Exports the TF in use as the TF tab's Export... asks (controller_export.cpp), on a
    /// worker thread; collect_export writes the files if the export still belongs to what is open.
    void start_export(const Requests::ExportTf& request);
    void collect_export();
    /// Stops a running export and drops it, saying `why` (nothing is written).
    void drop_export(const std::string& why);
    /// What is open now, as the owner jobs are started for and their results checked against.
    JobOwner current_owner() const { return {scene_->volume_generation(), scene_->tf_generation(), session_generation_}; }
    /// Stops all work once another volume is open (jobs hold snapshots, so nothing they read
    /// goes away; their results would belong to what is no longer open): an export stopped
    /// here is dropped, its files never written.
    void stop_jobs() {
        if (jobs_.tf_export) drop_export("another volume was opened while it ran");
        jobs_.stop_all();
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
    Jobs jobs_;
    std::uint64_t session_generation_ = 0;     // clustering sessions opened (or closed by another volume)
    std::optional<ExportReport> last_export_;  // the last export written, for the panel's table
    JobOwner last_export_owner_;               // shown only while the same volume and TF are
    std::string tf_source_;                    // the file the TF was last read from: never exported over
    nlohmann::json export_log_ = nlohmann::json::array();  // every export's outcome, for the frame log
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
    std::optional<std::array<float, 2>> scripted_pointer_;  // a "hover" action's window point
    int failures_ = 0;
    bool open_failed_ = false;  // the command line's FILE did not open in an unattended run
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
    std::array<std::pair<std::uint64_t, std::string>, Jobs::kKinds> logged_jobs_{};  // jobs_.all()'s ids and names as the last frame log entry saw them
    std::set<std::string> clipped_seen_;  // what the panel could not show whole, over the run
};

}  // namespace vistf::viewer
