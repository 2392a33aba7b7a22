#include "ui/viewer/script.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "compute/autotf/auto_tf.hpp"
#include "compute/cluster/overview.hpp"
#include "compute/cluster/voxel_features.hpp"
#include "compute/interop/tf_export.hpp"
#include "engine/tf/tf_widgets.hpp"
#include "engine/util/errors.hpp"
#include "ui/viewer/setting_ranges.hpp"
#include "ui/viewer/viewer_state.hpp"

namespace vistf::viewer {

namespace {

const std::vector<std::string> kKinds{"open", "tf", "save-tf", "camera", "drag", "scroll", "panel", "set", "run",
                                      "cancel", "wait", "frames", "resize", "screenshot", "expect", "close",
                                      "tf-widget", "tf-curve", "tf-click", "tf-drag", "cluster-toggle", "cluster-structure",
                                      "cluster-weight", "cluster-save", "use-variant", "attention", "rules-paint", "rules-click",
                                      "rules-learn", "rules-load", "rules-save", "cluster-fuse", "cluster-rename", "cluster-recolour",
                                      "export-tf", "hover", "cluster", "save-session"};

bool canvas_point(const nlohmann::json& p) {
    return p.is_array() && p.size() == 2 && p[0].is_number() && p[1].is_number() && p[0].get<double>() >= 0 && p[0].get<double>() <= 1 &&
           p[1].get<double>() >= 0 && p[1].get<double>() <= 1;
}

std::string joined(const std::vector<std::string>& names) {
    std::string s;
    for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
    return s;
}

void need(bool ok, const std::string& where, const std::string& what) {
    if (!ok) throw UsageError(where + ": " + what);
}

bool finite_number(const nlohmann::json& v) { return v.is_number() && std::isfinite(v.get<double>()); }

std::string number_text(double x) {
    std::ostringstream o;
    o << x;
    return o.str();
}

// `x` must lie in the range the panels' slider for `setting` has (setting_ranges.hpp).
void need_in_range(const nlohmann::json& x, std::string_view setting, const std::string& where, const std::string& what) {
    const SettingRange& r = setting_range(setting);
    need(finite_number(x) && x.get<double>() >= r.min && x.get<double>() <= r.max, where, what + " takes a number in " + number_text(r.min) + ".." + number_text(r.max));
}

// {"cluster": {...}}: `vistf cluster`'s options by their names without the dashes, each in
// the range the tab's field has.
void check_cluster_run(const nlohmann::json& v, const std::string& w) {
    const std::string known = "clusters, som, epochs, sample, mode, features, seed, overview, importance, size-floor, alpha, beta";
    need(v.is_object(), w, "\"cluster\" takes {" + known + "}, as vistf cluster's options");
    for (const auto& [key, x] : v.items()) {
        if (key == "clusters" || key == "som" || key == "epochs" || key == "seed") {
            const std::string range = key == "seed" ? "cluster-seed" : key;
            need(x.is_number_integer(), w, "cluster \"" + key + "\" takes an integer");
            need_in_range(x, range, w, "cluster \"" + key + "\"");
        } else if (key == "sample" || key == "size-floor") {
            need_in_range(x, key, w, "cluster \"" + key + "\"");
        } else if (key == "alpha" || key == "beta") {
            need_in_range(x, "overview-" + key, w, "cluster \"" + key + "\"");
        } else if (key == "mode") {
            need(x == "batch" || x == "online", w, "cluster \"mode\" is batch or online");
        } else if (key == "overview") {
            need(x.is_string() && parse_overview_style(x.get<std::string>()), w, "cluster \"overview\" is visibility or eq411");
        } else if (key == "importance") {
            need(x.is_string() && !x.get<std::string>().empty(), w, "cluster \"importance\" is uniform, size, or a JSON file of one weight per cluster");
        } else if (key == "features") {
            need(x.is_string(), w, "cluster \"features\" is a list such as \"int,gmag,d2\"");
            try {
                parse_features(x.get<std::string>());
            } catch (const InvalidParameter& e) {
                need(false, w, std::string("cluster \"features\": ") + e.what());
            }
        } else {
            need(false, w, "unknown cluster field \"" + key + "\" (known: " + known + ")");
        }
    }
}

void check(const Action& a) {
    const auto& v = a.arg;
    const std::string& w = a.where;
    if (a.kind == "open" || a.kind == "tf" || a.kind == "save-tf" || a.kind == "screenshot") {
        need(v.is_string() && !v.get<std::string>().empty(), w, "\"" + a.kind + "\" takes a path");
        if (a.kind == "screenshot") need(v.get<std::string>().ends_with(".png"), w, "\"screenshot\" writes a .png");
    } else if (a.kind == "camera") {
        need(v.is_object(), w, "\"camera\" takes an object");
        for (const auto& [key, x] : v.items()) {
            if (key == "view") need(x.is_string(), w, "camera \"view\" is +x -x +y -y +z -z");
            else if (key == "ortho") need(x.is_boolean(), w, "camera \"ortho\" is true or false");
            else if (key == "azimuth") need(finite_number(x), w, "camera \"azimuth\" must be a number");
            else if (key == "elevation" || key == "zoom") need_in_range(x, key, w, "camera \"" + key + "\"");
            else need(false, w, "unknown camera field \"" + key + "\" (known: azimuth, elevation, zoom, view, ortho)");
        }
    } else if (a.kind == "drag") {
        need(v.is_object() && v.contains("dx") && v.contains("dy") && finite_number(v["dx"]) && finite_number(v["dy"]), w,
             "\"drag\" takes {\"dx\": pixels, \"dy\": pixels, \"button\": left|right|middle}");
        if (v.contains("button")) {
            const auto& b = v["button"];
            need(b.is_string() && (b == "left" || b == "right" || b == "middle"), w, "drag \"button\" is left, right or middle");
        }
    } else if (a.kind == "scroll") {
        need(finite_number(v), w, "\"scroll\" takes a number of wheel steps");
    } else if (a.kind == "panel") {
        const auto& names = panel_names();
        need(v.is_string() && std::find(names.begin(), names.end(), v.get<std::string>()) != names.end(), w,
             "\"panel\" is one of " + joined(names));
    } else if (a.kind == "set") {
        const auto& names = setting_names();
        need(v.is_object() && v.contains("name") && v["name"].is_string() && v.contains("value"), w, "\"set\" takes {\"name\": ..., \"value\": ...}");
        need(std::find(names.begin(), names.end(), v["name"].get<std::string>()) != names.end(), w,
             "unknown setting \"" + v["name"].get<std::string>() + "\" (known: " + joined(names) + ")");
        need(finite_number(v["value"]) || v["value"].is_boolean() || v["value"].is_string(), w, "\"set\" value must be a number, boolean or string");
        const std::string name = v["name"].get<std::string>();
        if (has_setting_range(name)) need_in_range(v["value"], name, w, "\"" + name + "\"");
    } else if (a.kind == "run") {
        need(v == "auto-tf" || v == "compare", w, "\"run\" takes \"auto-tf\" or \"compare\" (the six variants)");
    } else if (a.kind == "cancel") {
        need(v == "auto-tf" || v == "export" || v == "attention" || v == "clusters", w,
             "\"cancel\" takes \"auto-tf\", \"export\", \"attention\" or \"clusters\" (a clustering run)");
    } else if (a.kind == "cluster") {
        check_cluster_run(v, w);
    } else if (a.kind == "save-session") {
        need(v.is_string() && v.get<std::string>().ends_with(".json"), w, "\"save-session\" takes a SESSION.json path");
    } else if (a.kind == "export-tf") {
        std::string formats;
        for (const auto f : kTfExportFormats) formats += std::string(formats.empty() ? "" : ", ") + name_of(f);
        const std::string usage = "\"export-tf\" takes {\"format\": " + formats + ", \"path\": file, \"wait\": true}";
        need(v.is_object() && v.contains("format") && v["format"].is_string() && v.contains("path") && v["path"].is_string(), w, usage);
        need(parse_tf_export_format(v["format"].get<std::string>()).has_value(), w, "export-tf \"format\" is one of " + formats);
        for (const auto& [key, x] : v.items()) {
            need(key == "format" || key == "path" || key == "wait", w, "unknown export-tf field \"" + key + "\" (known: format, path, wait)");
            if (key == "wait") need(x.is_boolean(), w, "export-tf \"wait\" is true (the default: the next action waits for it) or false");
        }
    } else if (a.kind == "use-variant") {
        need(v.is_string() && std::find(std::begin(kAutoTfComparisonTargets), std::end(kAutoTfComparisonTargets), v.get<std::string>()) !=
                                  std::end(kAutoTfComparisonTargets),
             w, "\"use-variant\" takes int, gmag, occ-int, occ-gmag, prop-int or prop-gmag");
    } else if (a.kind == "wait") {
        need(v == "auto-tf" || v == "render" || v == "rules" || v == "clusters" || v == "export" || v == "attention", w,
             "\"wait\" takes \"auto-tf\", \"rules\", \"clusters\" (a clustering run or a weight edit), \"export\", \"attention\" or \"render\"");
    } else if (a.kind == "frames") {
        need(v.is_number_integer() && v.get<long long>() >= 1 && v.get<long long>() <= 100000, w, "\"frames\" takes an integer in 1..100000");
    } else if (a.kind == "resize") {
        need(v.is_array() && v.size() == 2 && v[0].is_number_integer() && v[1].is_number_integer() && v[0].get<long long>() >= 0 &&
                 v[1].get<long long>() >= 0 && v[0].get<long long>() <= 8192 && v[1].get<long long>() <= 8192,
             w, "\"resize\" takes [width, height] in 0..8192 (0 minimises)");
    } else if (a.kind == "hover") {
        need(v.is_array() && v.size() == 2 && v[0].is_number() && v[1].is_number(), w, "\"hover\" takes [x, y], a window point");
    } else if (a.kind == "expect") {
        need(v.is_object() && v.size() == 1 && ((v.contains("status") && v["status"].is_string()) || (v.contains("error") && v["error"].is_boolean())), w,
             "\"expect\" takes {\"status\": \"substring\"} or {\"error\": true|false}");
    } else if (a.kind == "close") {
        need(v == true, w, "\"close\" takes true");
    } else if (a.kind == "tf-widget") {
        try {
            parse_widgets(nlohmann::json::array({v}), w);  // the TF file's widget format, checked now
        } catch (const InputError& e) {
            throw UsageError(e.what());  // in a script it is a usage error, as every other action's
        }
    } else if (a.kind == "cluster-toggle") {
        need(v.is_number_integer() && v.get<long long>() >= 1 && v.get<long long>() <= 65535, w, "\"cluster-toggle\" takes a cluster id (1-based)");
    } else if (a.kind == "cluster-weight") {
        need(v.is_object() && v.contains("cluster") && v["cluster"].is_number_integer() && v["cluster"].get<long long>() >= 1 && v.contains("weight") &&
                 v.contains("weight"),
             w, "\"cluster-weight\" takes {\"cluster\": id (1-based), \"weight\": a number}");
        need_in_range(v["weight"], "cluster-weight", w, "cluster-weight \"weight\"");
    } else if (a.kind == "cluster-save") {
        need(v.is_string() && !v.get<std::string>().empty(), w, "\"cluster-save\" takes a name for the shown clusters");
    } else if (a.kind == "cluster-structure") {
        need(v.is_string() && !v.get<std::string>().empty(), w, "\"cluster-structure\" takes a saved structure's name");
    } else if (a.kind == "attention") {
        need(v.is_object(), w, "\"attention\" takes {\"fixations\": [files], \"image\": ..., \"aoi\": ..., \"stimulus\": ..., \"eye\": ..., \"cutoff\": ...}");
        for (const auto& [key, x] : v.items()) {
            if (key == "fixations") {
                need(x.is_array() && !x.empty() && std::all_of(x.begin(), x.end(), [](const auto& f) { return f.is_string(); }), w,
                     "attention \"fixations\" is a list of files");
            } else if (key == "cutoff") {
                need_in_range(x, "cutoff", w, "attention \"cutoff\" (cycles per image)");
            } else {
                need(key == "image" || key == "aoi" || key == "stimulus" || key == "stimulus-msg" || key == "eye", w,
                     "unknown attention field \"" + key + "\" (known: fixations, image, aoi, stimulus, stimulus-msg, eye, cutoff)");
                need(x.is_string(), w, "attention \"" + key + "\" is a string");
            }
        }
    } else if (a.kind == "cluster-fuse") {
        need(v.is_array() && !v.empty() && std::all_of(v.begin(), v.end(), [](const auto& n) { return n.is_string(); }), w,
             "\"cluster-fuse\" takes a list of saved structures' names");
    } else if (a.kind == "cluster-rename") {
        need(v.is_object() && v.contains("from") && v["from"].is_string() && v.contains("to") && v["to"].is_string(), w,
             "\"cluster-rename\" takes {\"from\": name, \"to\": name}");
    } else if (a.kind == "cluster-recolour") {
        const auto unit = [](const nlohmann::json& x) { return x.is_number() && x.get<double>() >= 0 && x.get<double>() <= 1; };
        need(v.is_object() && v.contains("name") && v["name"].is_string() && v.contains("rgb") && v["rgb"].is_array() && v["rgb"].size() == 3 &&
                 std::all_of(v["rgb"].begin(), v["rgb"].end(), unit) && v.contains("opacity") && unit(v["opacity"]),
             w, "\"cluster-recolour\" takes {\"name\": structure, \"rgb\": [r, g, b], \"opacity\": a}, each in [0, 1]");
    } else if (a.kind == "rules-paint") {
        need(v.is_object() && v.contains("slice") && v["slice"].is_number_integer() && v["slice"].get<long long>() >= 0 &&
                 v["slice"].get<long long>() <= 65535 && v.contains("at") && v["at"].is_array() && v["at"].size() == 2 && finite_number(v["at"][0]) &&
                 finite_number(v["at"][1]) && std::abs(v["at"][0].get<double>()) <= 1e6 && std::abs(v["at"][1].get<double>()) <= 1e6,
             w, "\"rules-paint\" takes {\"slice\": k, \"at\": [column, row], \"radius\": voxels, \"erase\": false}");
        if (v.contains("radius")) need_in_range(v["radius"], "rules-brush", w, "rules-paint \"radius\" (voxels)");
        if (v.contains("erase")) need(v["erase"].is_boolean(), w, "rules-paint \"erase\" is true or false");
    } else if (a.kind == "rules-click") {
        need(v.is_array() && v.size() == 2 && finite_number(v[0]) && finite_number(v[1]), w, "\"rules-click\" takes [x, y] in window pixels");
    } else if (a.kind == "rules-learn") {
        need(v == true, w, "\"rules-learn\" takes true");
    } else if (a.kind == "rules-load" || a.kind == "rules-save") {
        need(v.is_string() && v.get<std::string>().ends_with(".json"), w, "\"" + a.kind + "\" takes a RULES.json path");
    } else if (a.kind == "tf-curve") {
        need(v == true, w, "\"tf-curve\" takes true (a new 1-D curve)");
    } else if (a.kind == "tf-click") {
        need(canvas_point(v), w, "\"tf-click\" takes [x, y] on the editor's canvas, each in [0, 1]");
    } else if (a.kind == "tf-drag") {
        need(v.is_object() && v.contains("from") && v.contains("to") && canvas_point(v["from"]) && canvas_point(v["to"]), w,
             "\"tf-drag\" takes {\"from\": [x, y], \"to\": [x, y]} on the editor's canvas, each in [0, 1]");
    }
}

}  // namespace

const std::vector<std::string>& setting_names() {
    static const std::vector<std::string> names{"window", "level", "slice-x", "slice-y", "slice-z", "show-slices", "shading", "step",
                                                "exposure", "target", "threshold", "use-prior", "prior-intensity", "prior-sigma", "iterations", "raise-opacity",
                                                "progressive", "show-clusters", "overview-alpha", "overview-beta", "show-attention", "rules-axis", "rules-k",
                                                "rules-context", "rules-seed", "rules-brush", "show-rules", "som-u-matrix"};
    return names;
}

std::vector<Action> parse_script(const std::string& text, const std::string& name) {
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::parse_error& e) {
        throw UsageError(name + ": not valid JSON (" + e.what() + ")");
    }
    if (!j.is_array()) throw UsageError(name + ": a script is a JSON array of actions");
    std::vector<Action> actions;
    for (std::size_t i = 0; i < j.size(); ++i) {
        const std::string where = name + ": action " + std::to_string(i + 1);
        const auto& a = j[i];
        need(a.is_object() && a.size() == 1, where, "each action is an object with one key");
        Action action{a.begin().key(), a.begin().value(), where};
        need(std::find(kKinds.begin(), kKinds.end(), action.kind) != kKinds.end(), where,
             "unknown action \"" + action.kind + "\" (known: " + joined(kKinds) + ")");
        check(action);
        actions.push_back(std::move(action));
    }
    return actions;
}

std::vector<Action> load_script(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw UsageError(path.string() + ": cannot read the script");
    std::ostringstream s;
    s << in.rdbuf();
    return parse_script(s.str(), path.string());
}

}  // namespace vistf::viewer
