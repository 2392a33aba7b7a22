#include "ui/viewer/script_requests.hpp"

#include <algorithm>

#include "compute/cluster/overview.hpp"
#include "compute/cluster/voxel_features.hpp"
#include "engine/tf/tf_widgets.hpp"
#include "engine/util/errors.hpp"
#include "ui/viewer/camera_control.hpp"

namespace vistf::viewer {

namespace {

void camera(const nlohmann::json& v, CameraSpec& c, const std::string& where) {
    if (v.contains("view")) {
        if (!is_axis_view(v["view"].get<std::string>())) throw UsageError(where + ": unknown view " + v["view"].dump());
        c.axis_view = v["view"].get<std::string>();
    }
    if (v.contains("azimuth") || v.contains("elevation")) c = orbit_equivalent(c);
    if (v.contains("azimuth")) c.azimuth_deg = v["azimuth"].get<double>();
    if (v.contains("elevation")) c.elevation_deg = v["elevation"].get<double>();  // the script's check keeps these in range
    if (v.contains("zoom")) c.zoom = v["zoom"].get<double>();
    if (v.contains("ortho")) c.orthographic = v["ortho"].get<bool>();
}

void attention(const nlohmann::json& v, AttentionView& av, const std::string& where) {
    if (v.contains("fixations")) av.fixation_files = v["fixations"].get<std::vector<std::string>>();
    av.image_path = v.value("image", std::string());
    av.aoi_path = v.value("aoi", std::string());
    av.stimulus = v.value("stimulus", std::string());
    av.stimulus_msg = v.value("stimulus-msg", std::string());
    if (v.contains("eye")) {
        const auto it = std::find(std::begin(kEyeChoices), std::end(kEyeChoices), v["eye"].get<std::string>());
        if (it == std::end(kEyeChoices)) throw UsageError(where + ": \"eye\" takes dominant, left, right or both");
        av.eye = static_cast<int>(it - std::begin(kEyeChoices));
    }
    if (v.contains("cutoff")) av.cutoff = v["cutoff"].get<double>();
    av.show = true;
}

// {"set": {"name": ..., "value": ...}}: the setting as its widget would change it.
void setting(const nlohmann::json& v, ViewerState& state, Requests& r, const std::string& where) {
    const std::string name = v["name"].get<std::string>();
    const auto& x = v["value"];
    const auto num = [&] {
        if (!x.is_number()) throw UsageError(where + ": \"" + name + "\" takes a number");
        return x.get<double>();
    };
    const auto flag = [&] {
        if (!x.is_boolean()) throw UsageError(where + ": \"" + name + "\" takes true or false");
        return x.get<bool>();
    };
    AutoTfSettings& s = state.auto_tf;
    RulesView& rv = state.rules;
    // Numbers with a range were checked against setting_ranges.hpp when the script was read,
    // which also says what their change asks for, as their sliders ask it.
    if (has_setting_range(name)) r.changed(setting_range(name).effect);
    if (name == "window") state.window = std::max(num(), 1e-9), r.slices_changed = true;
    else if (name == "level") state.level = num(), r.slices_changed = true;
    else if (name.starts_with("slice-")) state.slice[name[6] - 'x'] = std::max(0, static_cast<int>(num())), r.slices_changed = true;
    else if (name == "show-slices") state.show_slices = flag(), r.view_changed = r.slices_changed = true;
    else if (name == "shading") state.shading = flag(), r.view_changed = true;
    else if (name == "step") state.step = num();
    else if (name == "exposure") state.auto_exposure = false, state.exposure = num();
    else if (name == "threshold") s.threshold = num();
    else if (name == "use-prior") s.use_prior = flag();
    else if (name == "prior-intensity") s.prior_intensity = num();
    else if (name == "prior-sigma") s.prior_sigma = num();
    else if (name == "iterations") s.iterations = static_cast<int>(num());
    else if (name == "raise-opacity") s.raise_opacity = flag();
    else if (name == "show-clusters") state.clusters.active = flag(), r.clusters_changed = true;
    else if (name == "show-attention") state.attention.show = flag();
    else if (name == "som-u-matrix") state.clusters.over_u_matrix = flag();
    else if (name == "rules-axis") set_axis(rv, std::clamp(static_cast<int>(num()), 0, 2)), r.slices_changed = true;
    else if (name == "rules-k") rv.k = num(), rv.active = true;  // as the panel's slider: moving it shows what it enhances
    else if (name == "rules-context") rv.context = num(), rv.active = true;
    else if (name == "rules-brush") rv.brush = num();
    else if (name == "rules-seed") rv.seed = static_cast<int>(num());
    else if (name == "show-rules") rv.active = flag(), r.rules_changed = true;
    else if (name == "overview-alpha" || name == "overview-beta") {
        ClusterView& cv = state.clusters;
        set_overview(cv, name == "overview-alpha" ? num() : cv.alpha, name == "overview-beta" ? num() : cv.beta);
    } else if (name == "target") {
        const auto it = x.is_string() ? std::find(std::begin(kAutoTfTargets), std::end(kAutoTfTargets), x.get<std::string>()) : std::end(kAutoTfTargets);
        if (it == std::end(kAutoTfTargets)) throw UsageError(where + ": \"target\" takes int, gmag, occ-int or occ-gmag");
        s.target = static_cast<int>(it - std::begin(kAutoTfTargets));
    }
}

// {"cluster": {...}}: the run section's fields, as the panel's widgets set them.
void cluster_run(const nlohmann::json& v, ClusterRunSettings& s) {
    ClusterParams& p = s.params;
    if (v.contains("clusters")) p.clusters = v["clusters"].get<int>();
    if (v.contains("som")) p.som.size = v["som"].get<int>();
    if (v.contains("epochs")) p.som.epochs = v["epochs"].get<int>();
    if (v.contains("sample")) p.sample_fraction = v["sample"].get<double>();
    if (v.contains("mode")) p.som.mode = v["mode"] == "online" ? SomParams::Mode::online : SomParams::Mode::batch;
    if (v.contains("features")) p.features.features = parse_features(v["features"].get<std::string>());
    if (v.contains("seed")) p.seed = v["seed"].get<std::uint32_t>();
    if (v.contains("overview")) p.overview.style = *parse_overview_style(v["overview"].get<std::string>());  // checked when read
    if (v.contains("importance")) {
        const std::string i = v["importance"].get<std::string>();
        const bool word = i == "uniform" || i == "size";
        p.overview.balance.importance = word ? i : "weights";  // --importance FILE, as the CLI reads it
        if (!word) s.importance_file = i;
    }
    if (v.contains("size-floor")) p.overview.balance.size_floor = v["size-floor"].get<double>();
    if (v.contains("alpha")) p.overview.alpha = v["alpha"].get<double>();
    if (v.contains("beta")) p.overview.beta = v["beta"].get<double>();
}

ClusterView& session_of(ViewerState& state, const Action& a) {
    if (!state.clusters.session) throw UsageError(a.where + ": \"" + a.kind + "\" needs an open clustering session");
    return state.clusters;
}

}  // namespace

std::optional<Requests> requests_for(const Action& a, ViewerState& state, const ScriptContext& context) {
    const auto& v = a.arg;
    Requests r;
    if (a.kind == "open") r.open = v.get<std::string>();
    else if (a.kind == "tf") r.load_tf = v.get<std::string>();
    else if (a.kind == "save-tf") r.save_tf = v.get<std::string>();
    else if (a.kind == "camera") camera(v, state.camera, a.where), r.view_changed = true;
    else if (a.kind == "scroll") zoom(state.camera, v.get<double>()), r.view_changed = true;
    else if (a.kind == "tf-widget" || a.kind == "tf-curve" || a.kind == "tf-click" || a.kind == "tf-drag") {
        TfEditor& ed = state.editor;
        if (a.kind == "tf-widget") add_widget(ed, parse_widgets(nlohmann::json::array({v}), a.where).front());
        else if (a.kind == "tf-curve") start_curve(ed);
        else if (a.kind == "tf-click") click(ed, v[0].get<double>(), v[1].get<double>());
        else drag(ed, v["from"][0].get<double>(), v["from"][1].get<double>(), v["to"][0].get<double>(), v["to"][1].get<double>());
        r.tf_edited = true;
    } else if (a.kind == "attention") {
        attention(v, state.attention, a.where);
        r.run_attention = true;
    } else if (a.kind == "rules-paint") {
        RulesView& rv = state.rules;
        if (!context.has_volume) throw UsageError(a.where + ": \"rules-paint\" needs an open volume");
        const bool erase = rv.erase;
        const double brush = rv.brush;
        rv.erase = v.value("erase", false);
        rv.brush = v.value("radius", rv.brush);
        paint(rv, v["slice"].get<std::size_t>(), v["at"][0].get<double>(), v["at"][1].get<double>());
        rv.erase = erase;
        rv.brush = brush;
        state.slice[rv.axis] = v["slice"].get<int>();
        r.rules_painted = true;
    } else if (a.kind == "rules-learn") r.learn_rules = true;
    else if (a.kind == "rules-load") r.load_rules = v.get<std::string>();
    else if (a.kind == "rules-save") r.save_rules = v.get<std::string>();
    else if (a.kind == "cluster-weight") r.cluster_weight = Requests::ClusterWeight{v["cluster"].get<int>() - 1, v["weight"].get<float>()};
    else if (a.kind == "cluster-save") r.save_structure = v.get<std::string>();
    else if (a.kind == "cluster") cluster_run(v, state.cluster_run), r.run_clustering = true;
    else if (a.kind == "save-session") {
        state.clusters.save_path = v.get<std::string>();  // the tab's field shows where it went
        r.save_session = v.get<std::string>();
    }
    else if (a.kind == "cluster-fuse") {
        ClusterView& cv = session_of(state, a);
        if (!show_fused(cv, v.get<std::vector<std::string>>())) throw UsageError(a.where + ": a structure named there is not saved in the session");
        cv.active = true;
        r.clusters_changed = true;
    } else if (a.kind == "cluster-rename" || a.kind == "cluster-recolour") {
        ClusterView& cv = session_of(state, a);
        // As the panel's controls wait: the edit's copy of the session would write over it.
        if (context.cluster_edit_running) throw UsageError(a.where + ": \"" + a.kind + "\" while a weight edit runs; {\"wait\": \"clusters\"} first");
        if (a.kind == "cluster-rename") rename_structure(cv, v["from"].get<std::string>(), v["to"].get<std::string>());
        else restyle_structure(cv, v["name"].get<std::string>(), v["rgb"].get<std::array<float, 3>>(), v["opacity"].get<float>());
        r.structures_edited = r.clusters_changed = true;
    } else if (a.kind == "cluster-toggle" || a.kind == "cluster-structure") {
        ClusterView& cv = session_of(state, a);
        if (a.kind == "cluster-toggle") {
            const int id = v.get<int>();
            if (id < 1 || id > cv.session->centres.k)
                throw UsageError(a.where + ": cluster " + std::to_string(id) + " is not in 1.." + std::to_string(cv.session->centres.k));
            toggle(cv, id - 1);
        } else if (!show_structure(cv, v.get<std::string>())) {
            throw UsageError(a.where + ": the session has no structure \"" + v.get<std::string>() + "\"");
        }
        cv.active = true;
        r.clusters_changed = true;
    } else if (a.kind == "panel") state.force_open_panel = v.get<std::string>();
    else if (a.kind == "set" && v["name"] != "progressive") setting(v, state, r, a.where);
    else if (a.kind == "run") (v == "compare" ? r.run_comparison : r.run_auto_tf) = true;
    else if (a.kind == "use-variant") {
        if (!context.has_comparison) throw UsageError(a.where + ": \"use-variant\" needs a finished comparison (run \"compare\", wait \"auto-tf\")");
        r.use_variant = v.get<std::string>();
    } else if (a.kind == "export-tf") {
        // As the panel's button does: the section's format and file, then the same request.
        TfExportSettings& e = state.tf_export;
        const auto format = parse_tf_export_format(v["format"].get<std::string>());  // checked when the script was read
        e.format = static_cast<int>(std::find(std::begin(kTfExportFormats), std::end(kTfExportFormats), *format) - std::begin(kTfExportFormats));
        e.path = v["path"].get<std::string>();
        e.path_edited = true;
        r.export_tf = Requests::ExportTf{format_of(e), e.path};
    } else if (a.kind == "cancel") {
        (v == "export" ? r.cancel_export : v == "attention" ? r.cancel_attention : v == "clusters" ? r.cancel_clustering : r.cancel_auto_tf) = true;
    } else {
        return std::nullopt;
    }
    return r;
}

}  // namespace vistf::viewer
