#include "engine/tf/interop/paraview_preset.hpp"

#include <nlohmann/json.hpp>

#include "engine/tf/interop/json_input.hpp"
#include "engine/util/errors.hpp"

namespace vistf {

namespace {

std::vector<double> numbers(const nlohmann::json& o, const char* key, std::size_t stride, const std::string& where) {
    if (!o.contains(key)) throw InputError(where + " has no \"" + key + "\"");
    const auto& a = o[key];
    if (!a.is_array() || a.empty() || a.size() % stride != 0)
        throw InputError(where + ": \"" + key + "\" must be a non-empty array of " + std::to_string(stride) + " numbers per point");
    std::vector<double> v;
    for (std::size_t k = 0; k < a.size(); ++k) {
        if (!a[k].is_number()) throw InputError(where + ": \"" + key + "\"[" + std::to_string(k) + "] is not a number");
        v.push_back(a[k].get<double>());
    }
    return v;
}

}  // namespace

std::vector<SeparableTf> parse_paraview_presets(std::string_view text, const std::string& file) {
    return paraview_presets_from(parse_json_input(text, file), file);
}

std::vector<SeparableTf> paraview_presets_from(nlohmann::json j, const std::string& file) {
    if (j.is_object()) j = nlohmann::json::array({j});
    if (!j.is_array() || j.empty()) throw InputError(file + ": a ParaView preset file is an array of presets");
    std::vector<SeparableTf> out;
    for (std::size_t n = 0; n < j.size(); ++n) {
        const auto& o = j[n];
        std::string where = file + ": preset " + std::to_string(n + 1);
        if (!o.is_object()) throw InputError(where + " is not an object");
        SeparableTf s;
        s.name = o.contains("Name") && o["Name"].is_string() ? o["Name"].get<std::string>() : "preset " + std::to_string(n + 1);
        where += " (" + s.name + ")";
        const auto rgb = numbers(o, "RGBPoints", 4, where);
        for (std::size_t k = 0; k < rgb.size(); k += 4) s.color.push_back({rgb[k], {rgb[k + 1], rgb[k + 2], rgb[k + 3]}});
        // A colour map without opacity is kept (a file of presets mixes both), with no
        // scalar opacity; choosing it as a TF is refused (foreign_tf.cpp).
        if (o.contains("Points")) {
            const auto pts = numbers(o, "Points", 4, where);
            for (std::size_t k = 0; k < pts.size(); k += 4) s.scalar_opacity.push_back({pts[k], pts[k + 1], pts[k + 2], pts[k + 3]});
        }
        s.opacity_unit_mm = 1.0;
        validate(s, where, false);
        out.push_back(std::move(s));
    }
    return out;
}

std::string write_paraview_preset(const SeparableTf& s) {
    nlohmann::json rgb = nlohmann::json::array(), pts = nlohmann::json::array();
    for (const auto& p : s.color) rgb.insert(rgb.end(), {p.x, p.rgb[0], p.rgb[1], p.rgb[2]});
    for (const auto& p : s.scalar_opacity) pts.insert(pts.end(), {p.x, p.y, p.midpoint, p.sharpness});
    nlohmann::json preset = {{"Name", s.name}, {"ColorSpace", "RGB"}, {"Creator", "vistf"}, {"RGBPoints", rgb}};
    if (!pts.empty()) preset["Points"] = pts;  // a colour map without opacity has none
    return nlohmann::json::array({preset}).dump(2) + "\n";
}

}  // namespace vistf
