#include "engine/tf/transfer_function.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

#include "engine/tf/tf_widgets.hpp"
#include "engine/util/atomic_file.hpp"
#include "engine/util/errors.hpp"

namespace vistf {

std::array<float, 4> parse_tf_rgba(const nlohmann::json& v, const std::string& where) {
    if (!v.is_array() || v.size() != 4) throw InputError(where + ": an RGBA entry must be an array of 4 numbers");
    std::array<float, 4> c{};
    for (int k = 0; k < 4; ++k) {
        if (!v[k].is_number()) throw InputError(where + ": RGBA values must be numbers");
        const double x = v[k].get<double>();
        if (!(x >= 0 && x <= 1)) throw InputError(where + ": RGBA value " + std::to_string(x) + " is outside [0, 1]");
        c[k] = static_cast<float>(x);
    }
    return c;
}

namespace {

std::vector<ControlPoint> parse_points(const nlohmann::json& j, const std::string& name) {
    if (!j.is_array() || j.size() < 1) throw InputError(name + ": \"control_points\" must be a non-empty array");
    std::vector<ControlPoint> pts;
    for (std::size_t i = 0; i < j.size(); ++i) {
        const std::string where = name + ": control point " + std::to_string(i);
        if (!j[i].is_object() || !j[i].contains("x") || !j[i]["x"].is_number() || !j[i].contains("rgba"))
            throw InputError(where + " needs \"x\" (0..1) and \"rgba\"");
        const double x = j[i]["x"].get<double>();
        if (!(x >= 0 && x <= 1)) throw InputError(where + ": x = " + std::to_string(x) + " is outside [0, 1]");
        pts.push_back({x, parse_tf_rgba(j[i]["rgba"], where)});
    }
    return pts;
}

}  // namespace

TransferFunction from_control_points(std::vector<ControlPoint> points, std::uint32_t bins) {
    std::stable_sort(points.begin(), points.end(), [](const ControlPoint& a, const ControlPoint& b) { return a.x < b.x; });
    TransferFunction tf;
    tf.intensity_bins = bins;
    tf.rgba.resize(bins);
    for (std::uint32_t i = 0; i < bins; ++i) {
        const double x = (i + 0.5) / bins;
        std::array<float, 4> c = points.front().rgba;
        if (x >= points.back().x) c = points.back().rgba;
        else
            for (std::size_t k = 0; k + 1 < points.size(); ++k)
                if (x >= points[k].x && x < points[k + 1].x) {
                    const double w = points[k + 1].x > points[k].x ? (x - points[k].x) / (points[k + 1].x - points[k].x) : 0.0;
                    for (int ch = 0; ch < 4; ++ch)
                        c[ch] = static_cast<float>(points[k].rgba[ch] * (1 - w) + points[k + 1].rgba[ch] * w);
                    break;
                }
        tf.rgba[i] = c;
    }
    nlohmann::json cp = nlohmann::json::array();
    for (const auto& p : points) cp.push_back({{"x", p.x}, {"rgba", p.rgba}});
    tf.control_points = cp;
    return tf;
}

TransferFunction parse_transfer_function(const nlohmann::json& j, const std::string& name) {
    if (!j.is_object()) throw InputError(name + ": a transfer function must be a JSON object");
    std::uint32_t ni = 256, ng = 1;
    if (j.contains("resolution")) {
        const auto& r = j["resolution"];
        if (!r.is_array() || r.size() != 2 || !r[0].is_number_unsigned() || !r[1].is_number_unsigned())
            throw InputError(name + ": \"resolution\" must be [intensity_bins, gradient_bins]");
        ni = r[0].get<std::uint32_t>();
        ng = r[1].get<std::uint32_t>();
        if (ni < 1 || ni > 4096 || ng < 1 || ng > 4096)
            throw InputError(name + ": \"resolution\" bins must be in 1..4096, got [" + std::to_string(ni) + ", " + std::to_string(ng) + "]");
    }
    TransferFunction tf;
    if (j.contains("rgba")) {
        const auto& a = j["rgba"];
        if (!a.is_array() || a.size() != std::size_t{ni} * ng)
            throw InputError(name + ": \"rgba\" has " + std::to_string(a.is_array() ? a.size() : 0) + " entries; resolution " +
                             std::to_string(ni) + " x " + std::to_string(ng) + " needs " + std::to_string(std::size_t{ni} * ng));
        tf.rgba.reserve(a.size());
        for (std::size_t i = 0; i < a.size(); ++i) tf.rgba.push_back(parse_tf_rgba(a[i], name + ": rgba[" + std::to_string(i) + "]"));
        tf.intensity_bins = ni;
        tf.gradient_bins = ng;
        if (j.contains("control_points")) tf.control_points = j["control_points"];
        if (j.contains("widgets")) tf.widgets = widgets_to_json(parse_widgets(j["widgets"], name));
    } else if (j.contains("widgets")) {
        tf = from_widgets(parse_widgets(j["widgets"], name), ni, j.contains("resolution") ? ng : 64);
    } else if (j.contains("control_points")) {
        if (ng != 1) throw InputError(name + ": control points define a 1-D TF; give \"rgba\" for a 2-D one");
        tf = from_control_points(parse_points(j["control_points"], name), ni);
    } else {
        throw InputError(name + ": a transfer function needs \"rgba\", \"control_points\" or \"widgets\"");
    }
    if (j.contains("opacity_unit_mm")) {
        const auto& u = j["opacity_unit_mm"];
        if (!u.is_number() || !(u.get<double>() > 0) || !std::isfinite(u.get<double>()))
            throw InputError(name + ": \"opacity_unit_mm\" must be a length in mm above 0");
        tf.opacity_unit_mm = u.get<double>();
    }
    if (j.contains("gradient_unit")) {
        const auto& u = j["gradient_unit"];
        if (u == "mean_voxel") tf.gradient_unit = TransferFunction::GradientUnit::mean_voxel;
        else if (u != "mm") throw InputError(name + ": \"gradient_unit\" must be \"mm\" or \"mean_voxel\"");
    }
    if (j.contains("domain")) {
        const auto& d = j["domain"];
        if (!d.is_object()) throw InputError(name + ": \"domain\" must be an object");
        if (d.contains("intensity") && !(d["intensity"].is_string() && d["intensity"] == "auto")) {
            const auto& v = d["intensity"];
            if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number() || !(v[1].get<double>() > v[0].get<double>()))
                throw InputError(name + ": domain \"intensity\" must be \"auto\" or [min, max] with max > min");
            tf.intensity_domain = std::array<double, 2>{v[0].get<double>(), v[1].get<double>()};
        }
        if (d.contains("gradient") && !(d["gradient"].is_string() && d["gradient"] == "auto")) {
            const auto& v = d["gradient"];
            if (!v.is_array() || v.size() != 2 || !v[1].is_number() || !(v[1].get<double>() > 0))
                throw InputError(name + ": domain \"gradient\" must be \"auto\" or [0, max] with max > 0");
            tf.gradient_max = v[1].get<double>();
        }
    }
    if (j.contains("provenance")) tf.provenance = j["provenance"];
    return tf;
}

std::optional<std::string> provenance_input(const TransferFunction& tf) {
    if (!tf.provenance.is_object() || !tf.provenance.contains("input") || !tf.provenance["input"].is_string()) return std::nullopt;
    return tf.provenance["input"].get<std::string>();
}

TransferFunction gradient_in_mm(TransferFunction tf, const std::array<double, 3>& spacing) {
    if (tf.gradient_unit == TransferFunction::GradientUnit::mm) return tf;
    if (tf.gradient_max) *tf.gradient_max /= (spacing[0] + spacing[1] + spacing[2]) / 3;
    tf.gradient_unit = TransferFunction::GradientUnit::mm;
    return tf;
}

TransferFunction load_transfer_function(const std::filesystem::path& path) {
    std::ifstream f(path);
    if (!f) throw InputError(path.string() + ": cannot open transfer function");
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(f);
    } catch (const nlohmann::json::exception& e) {
        throw InputError(path.string() + ": not valid JSON (" + e.what() + ")");
    }
    return parse_transfer_function(j, path.string());
}

nlohmann::json to_json(const TransferFunction& tf) {
    nlohmann::json j;
    j["format"] = "vistf-transfer-function";
    j["version"] = 1;
    j["kind"] = tf.is_2d() ? "2d" : "1d";
    j["domain"] = {{"intensity", tf.intensity_domain ? nlohmann::json(*tf.intensity_domain) : nlohmann::json("auto")},
                   {"gradient", tf.gradient_max ? nlohmann::json({0.0, *tf.gradient_max}) : nlohmann::json("auto")},
                   {"gradient_normalization", "99.9th percentile of gradient magnitude when auto"}};
    j["resolution"] = {tf.intensity_bins, tf.gradient_bins};
    if (tf.opacity_unit_mm) j["opacity_unit_mm"] = *tf.opacity_unit_mm;
    if (tf.gradient_unit == TransferFunction::GradientUnit::mean_voxel) j["gradient_unit"] = "mean_voxel";
    j["rgba"] = tf.rgba;
    if (!tf.control_points.is_null()) j["control_points"] = tf.control_points;
    if (!tf.widgets.is_null()) j["widgets"] = tf.widgets;
    j["provenance"] = tf.provenance;
    return j;
}

void save_transfer_function(const std::filesystem::path& path, const TransferFunction& tf) {
    write_file_atomically(path, to_json(tf).dump(1) + "\n");
}

}  // namespace vistf
