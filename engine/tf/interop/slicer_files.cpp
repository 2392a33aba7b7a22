#include "engine/tf/interop/slicer_files.hpp"

#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "engine/tf/interop/json_input.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"

namespace vistf {

using namespace text;

namespace {

constexpr const char* kSchema =
    "https://raw.githubusercontent.com/Slicer/Slicer/main/Modules/Loadable/VolumeRendering/Resources/Schema/"
    "volume-property-schema-v1.0.0.json#";

std::string number(double v) { return text::format_g(v, 15); }

std::string counted(const std::vector<double>& values) {
    std::string s = std::to_string(values.size());
    for (double v : values) s += " " + number(v);
    return s;
}

std::vector<FunctionPoint> function_points(const std::vector<double>& v) {
    std::vector<FunctionPoint> pts;
    for (std::size_t k = 0; k + 1 < v.size(); k += 2) pts.push_back({v[k], v[k + 1]});
    return pts;
}
std::vector<ColorPoint> color_points(const std::vector<double>& v) {
    std::vector<ColorPoint> pts;
    for (std::size_t k = 0; k + 3 < v.size(); k += 4) pts.push_back({v[k], {v[k + 1], v[k + 2], v[k + 3]}});
    return pts;
}
std::vector<double> flat(const std::vector<FunctionPoint>& pts) {
    std::vector<double> v;
    for (const auto& p : pts) v.insert(v.end(), {p.x, p.y});
    return v;
}
std::vector<double> flat(const std::vector<ColorPoint>& pts) {
    std::vector<double> v;
    for (const auto& p : pts) v.insert(v.end(), {p.x, p.rgb[0], p.rgb[1], p.rgb[2]});
    return v;
}

// Slicer's gradient opacity when a TF has none: 1 over the whole range.
std::vector<FunctionPoint> gradient_or_one(const SeparableTf& s) {
    if (!s.gradient_opacity.empty()) return s.gradient_opacity;
    return {{0, 1}, {255, 1}};
}

// A .vp or presets.xml holds no unit distance: Slicer's is 1 mm, so other units convert.
std::vector<FunctionPoint> opacity_per_mm(const SeparableTf& s) { return with_opacity_unit(s, 1.0).scalar_opacity; }

}  // namespace

std::vector<double> parse_counted_values(std::string_view text, std::size_t stride, const std::string& where) {
    const auto tokens = split(text);
    if (tokens.empty()) throw InputError(where + ": empty; expected the number of values, then the values");
    const auto n = parse_int(tokens[0]);
    if (!n || *n < 0) throw InputError(where + ": \"" + std::string(tokens[0]) + "\" is not a count of values");
    if (static_cast<std::size_t>(*n) != tokens.size() - 1)
        throw InputError(where + ": the count says " + std::to_string(*n) + " values but " + std::to_string(tokens.size() - 1) + " follow");
    if (*n % static_cast<std::int64_t>(stride) != 0)
        throw InputError(where + ": " + std::to_string(*n) + " values do not make points of " + std::to_string(stride));
    std::vector<double> v;
    for (std::size_t k = 1; k < tokens.size(); ++k) {
        const auto x = parse_double(tokens[k]);
        if (!x || !std::isfinite(*x)) throw InputError(where + ": value " + std::to_string(k) + " (\"" + std::string(tokens[k]) + "\") is not a number");
        v.push_back(*x);
    }
    return v;
}

SeparableTf parse_slicer_vp(std::string_view text, const std::string& file) {
    std::vector<std::pair<int, std::string_view>> lines;
    for_each_content_line(text, [&](int n, std::string_view l) { lines.emplace_back(n, l); });
    if (lines.size() != 9)
        throw InputError(file + ": a Slicer .vp file has 9 lines (interpolation, shade, diffuse, ambient, specular, specular power, "
                                "scalar opacity, gradient opacity, colour); this one has " + std::to_string(lines.size()));
    auto at = [&](std::size_t k) { return file + " line " + std::to_string(lines[k].first); };
    auto scalar = [&](std::size_t k) {
        const auto v = parse_double(lines[k].second);
        if (!v || !std::isfinite(*v)) throw InputError(at(k) + ": \"" + std::string(lines[k].second) + "\" is not a number");
        return *v;
    };
    SeparableTf s;
    s.name = file;
    const double interpolation = scalar(0), shade = scalar(1);
    if (interpolation != 0 && interpolation != 1 && interpolation != 2)
        throw InputError(at(0) + ": the interpolation must be 0 (nearest), 1 (linear) or 2 (cubic)");
    if (shade != 0 && shade != 1) throw InputError(at(1) + ": shade must be 0 or 1");
    s.interpolation = static_cast<int>(interpolation);
    s.shade = shade == 1;
    s.diffuse = scalar(2);
    s.ambient = scalar(3);
    s.specular = scalar(4);
    s.specular_power = scalar(5);
    s.scalar_opacity = function_points(parse_counted_values(lines[6].second, 2, at(6) + " (scalar opacity)"));
    s.gradient_opacity = function_points(parse_counted_values(lines[7].second, 2, at(7) + " (gradient opacity)"));
    s.color = color_points(parse_counted_values(lines[8].second, 4, at(8) + " (colour)"));
    validate(s, file);
    return s;
}

// A .vp holds (x, y) pairs only: midpoints and sharpness are not kept (Slicer's are the
// defaults, 0.5 and 0); the .vp.json keeps them.
std::string write_slicer_vp(const SeparableTf& s) {
    return std::to_string(s.interpolation) + "\n" + (s.shade ? "1" : "0") + "\n" + number(s.diffuse) + "\n" + number(s.ambient) + "\n" +
           number(s.specular) + "\n" + number(s.specular_power) + "\n" + counted(flat(opacity_per_mm(s))) + "\n" +
           counted(flat(gradient_or_one(s))) + "\n" + counted(flat(s.color)) + "\n";
}

SeparableTf parse_slicer_vp_json(std::string_view text, const std::string& file) { return slicer_vp_json_from(parse_json_input(text, file), file); }

SeparableTf slicer_vp_json_from(const nlohmann::json& j, const std::string& file) {
    auto field = [&](const nlohmann::json& o, const char* key, const std::string& where) -> const nlohmann::json& {
        if (!o.is_object() || !o.contains(key)) throw InputError(file + ": " + where + " has no \"" + key + "\"");
        return o[key];
    };
    auto num = [&](const nlohmann::json& v, const std::string& where) {
        if (!v.is_number()) throw InputError(file + ": " + where + " must be a number");
        return v.get<double>();
    };
    const auto& props = field(j, "volumeProperties", "the file");
    if (!props.is_array() || props.empty()) throw InputError(file + ": \"volumeProperties\" must be a non-empty array");
    const auto& vp = props[0];
    const auto& comps = field(vp, "components", "volumeProperties[0]");
    if (!comps.is_array() || comps.empty()) throw InputError(file + ": volumeProperties[0].components must be a non-empty array");
    const auto& c = comps[0];
    const std::string cw = "volumeProperties[0].components[0]";
    SeparableTf s;
    s.name = file;
    if (vp.contains("interpolationType")) {
        const auto& t = vp["interpolationType"];
        if (t == "nearest") s.interpolation = 0;
        else if (t == "linear") s.interpolation = 1;
        else if (t == "cubic") s.interpolation = 2;
        else throw InputError(file + ": volumeProperties[0].interpolationType must be \"nearest\", \"linear\" or \"cubic\"");
    }
    if (vp.contains("effectiveRange")) {
        const auto& r = vp["effectiveRange"];
        if (!r.is_array() || r.size() != 2) throw InputError(file + ": volumeProperties[0].effectiveRange must be [lo, hi]");
        s.effective_range = {num(r[0], "effectiveRange[0]"), num(r[1], "effectiveRange[1]")};
    }
    if (c.contains("shade")) {
        if (!c["shade"].is_boolean()) throw InputError(file + ": " + cw + ".shade must be true or false");
        s.shade = c["shade"].get<bool>();
    }
    if (c.contains("lighting")) {
        const auto& l = c["lighting"];
        const std::string lw = cw + ".lighting";
        s.ambient = num(field(l, "ambient", lw), lw + ".ambient");
        s.diffuse = num(field(l, "diffuse", lw), lw + ".diffuse");
        s.specular = num(field(l, "specular", lw), lw + ".specular");
        s.specular_power = num(field(l, "specularPower", lw), lw + ".specularPower");
    }
    s.opacity_unit_mm = c.contains("scalarOpacityUnitDistance") ? num(c["scalarOpacityUnitDistance"], cw + ".scalarOpacityUnitDistance") : 1.0;
    auto points = [&](const char* key) -> const nlohmann::json& {
        const auto& p = field(field(c, key, cw), "points", cw + "." + key);
        if (!p.is_array()) throw InputError(file + ": " + cw + "." + key + ".points must be an array");
        return p;
    };
    auto function = [&](const char* key) {
        std::vector<FunctionPoint> out;
        const auto& p = points(key);
        for (std::size_t k = 0; k < p.size(); ++k) {
            const std::string w = cw + "." + key + ".points[" + std::to_string(k) + "]";
            FunctionPoint fp{num(field(p[k], "x", w), w + ".x"), num(field(p[k], "y", w), w + ".y")};
            if (p[k].contains("midpoint")) fp.midpoint = num(p[k]["midpoint"], w + ".midpoint");
            if (p[k].contains("sharpness")) fp.sharpness = num(p[k]["sharpness"], w + ".sharpness");
            out.push_back(fp);
        }
        return out;
    };
    s.scalar_opacity = function("scalarOpacity");
    const bool no_gradient = c.contains("disableGradientOpacity") && c["disableGradientOpacity"].is_boolean() && c["disableGradientOpacity"].get<bool>();
    if (c.contains("gradientOpacity") && !no_gradient) s.gradient_opacity = function("gradientOpacity");
    const auto& cp = points("rgbTransferFunction");
    for (std::size_t k = 0; k < cp.size(); ++k) {
        const std::string w = cw + ".rgbTransferFunction.points[" + std::to_string(k) + "]";
        const auto& col = field(cp[k], "color", w);
        if (!col.is_array() || col.size() != 3) throw InputError(file + ": " + w + ".color must be [r, g, b]");
        ColorPoint p{num(field(cp[k], "x", w), w + ".x"), {num(col[0], w + ".color"), num(col[1], w + ".color"), num(col[2], w + ".color")}};
        if (cp[k].contains("midpoint")) p.midpoint = num(cp[k]["midpoint"], w + ".midpoint");
        if (cp[k].contains("sharpness")) p.sharpness = num(cp[k]["sharpness"], w + ".sharpness");
        s.color.push_back(p);
    }
    validate(s, file);
    return s;
}

std::string write_slicer_vp_json(const SeparableTf& s) {
    auto function = [](const std::vector<FunctionPoint>& pts) {
        nlohmann::json a = nlohmann::json::array();
        for (const auto& p : pts) a.push_back({{"x", p.x}, {"y", p.y}, {"midpoint", p.midpoint}, {"sharpness", p.sharpness}});
        return nlohmann::json{{"points", a}};
    };
    nlohmann::json colors = nlohmann::json::array();
    for (const auto& p : s.color) colors.push_back({{"x", p.x}, {"color", p.rgb}, {"midpoint", p.midpoint}, {"sharpness", p.sharpness}});
    nlohmann::json component = {{"componentWeight", 1.0},
                                {"shade", s.shade},
                                {"lighting", {{"ambient", s.ambient}, {"diffuse", s.diffuse}, {"specular", s.specular}, {"specularPower", s.specular_power}}},
                                {"disableGradientOpacity", s.gradient_opacity.empty()},
                                {"scalarOpacityUnitDistance", s.opacity_unit_mm.value_or(1.0)},
                                {"scalarOpacity", function(s.scalar_opacity)},
                                {"gradientOpacity", function(gradient_or_one(s))},
                                {"rgbTransferFunction", {{"points", colors}}}};
    static const char* const kInterpolation[] = {"nearest", "linear", "cubic"};
    nlohmann::json vp = {{"interpolationType", kInterpolation[std::clamp(s.interpolation, 0, 2)]},
                         {"independentComponents", true},
                         {"components", {component}}};
    if (s.effective_range.size() == 2) vp["effectiveRange"] = s.effective_range;
    return nlohmann::json{{"@schema", kSchema}, {"volumeProperties", {vp}}}.dump(2) + "\n";
}

namespace {

// A small reader of XML elements and their attributes: enough for presets.xml and MRML
// scenes, which hold no CDATA in <VolumeProperty>. Entities are decoded; anything else
// unexpected is an error naming the line.
struct XmlElement {
    int line = 0;
    std::vector<std::pair<std::string, std::string>> attributes;
    const std::string* find(std::string_view key) const {
        for (const auto& [k, v] : attributes)
            if (k == key) return &v;
        return nullptr;
    }
};

std::string decode_entities(std::string_view v, const std::string& where) {
    std::string out;
    for (std::size_t k = 0; k < v.size(); ++k) {
        if (v[k] != '&') {
            out += v[k];
            continue;
        }
        const auto end = v.find(';', k);
        if (end == std::string_view::npos) throw InputError(where + ": an '&' starts no entity");
        const std::string_view e = v.substr(k + 1, end - k - 1);
        if (e == "amp") out += '&';
        else if (e == "lt") out += '<';
        else if (e == "gt") out += '>';
        else if (e == "quot") out += '"';
        else if (e == "apos") out += '\'';
        else throw InputError(where + ": unknown entity &" + std::string(e) + ";");
        k = end;
    }
    return out;
}

std::vector<XmlElement> elements_named(std::string_view xml, std::string_view tag, const std::string& file) {
    std::vector<XmlElement> out;
    const std::string open = "<" + std::string(tag);
    std::size_t pos = 0, counted_to = 0;
    int line = 1;  // counted as the search moves on, so a long file costs one pass
    while ((pos = xml.find(open, pos)) != std::string_view::npos) {
        const std::size_t after = pos + open.size();
        if (after < xml.size() && !std::isspace(static_cast<unsigned char>(xml[after])) && xml[after] != '/' && xml[after] != '>') {
            pos = after;  // a longer tag name (e.g. <VolumePropertyStorage)
            continue;
        }
        XmlElement e;
        line += static_cast<int>(std::count(xml.begin() + static_cast<std::ptrdiff_t>(counted_to), xml.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
        counted_to = pos;
        e.line = line;
        const std::string where = file + " line " + std::to_string(e.line);
        std::size_t k = after;
        for (;;) {
            while (k < xml.size() && std::isspace(static_cast<unsigned char>(xml[k]))) ++k;
            if (k >= xml.size()) throw InputError(where + ": <" + std::string(tag) + "> is not closed");
            if (xml[k] == '>' || xml[k] == '/') break;
            const std::size_t name_start = k;
            while (k < xml.size() && xml[k] != '=' && !std::isspace(static_cast<unsigned char>(xml[k])) && xml[k] != '>' && xml[k] != '/') ++k;
            const std::string name(xml.substr(name_start, k - name_start));
            while (k < xml.size() && std::isspace(static_cast<unsigned char>(xml[k]))) ++k;
            if (k >= xml.size() || xml[k] != '=') throw InputError(where + ": attribute \"" + name + "\" has no value");
            ++k;
            while (k < xml.size() && std::isspace(static_cast<unsigned char>(xml[k]))) ++k;
            if (k >= xml.size() || (xml[k] != '"' && xml[k] != '\'')) throw InputError(where + ": attribute \"" + name + "\" is not quoted");
            const char quote = xml[k++];
            const auto end = xml.find(quote, k);
            if (end == std::string_view::npos) throw InputError(where + ": attribute \"" + name + "\" is not closed");
            e.attributes.emplace_back(name, decode_entities(xml.substr(k, end - k), where));
            k = end + 1;
        }
        out.push_back(std::move(e));
        pos = k;
    }
    return out;
}

std::string xml_escape(const std::string& v) {
    std::string out;
    for (char c : v) {
        if (c == '&') out += "&amp;";
        else if (c == '<') out += "&lt;";
        else if (c == '>') out += "&gt;";
        else if (c == '"') out += "&quot;";
        else out += c;
    }
    return out;
}

}  // namespace

std::vector<SeparableTf> parse_slicer_presets(std::string_view xml, const std::string& file) {
    std::vector<SeparableTf> out;
    for (const auto& e : elements_named(xml, "VolumeProperty", file)) {
        const std::string* name = e.find("name");
        const std::string where = file + " line " + std::to_string(e.line) + (name ? " (" + *name + ")" : "");
        auto attr = [&](const char* key) -> const std::string& {
            const std::string* v = e.find(key);
            if (!v) throw InputError(where + ": <VolumeProperty> has no attribute \"" + key + "\"");
            return *v;
        };
        auto scalar = [&](const char* key, double fallback) {
            const std::string* v = e.find(key);
            if (!v) return fallback;
            const auto x = parse_double(trim(std::string_view(*v)));
            if (!x || !std::isfinite(*x)) throw InputError(where + ": attribute \"" + key + "\" (\"" + *v + "\") is not a number");
            return *x;
        };
        SeparableTf s;
        s.name = name ? *name : "VolumeProperty at line " + std::to_string(e.line);
        s.scalar_opacity = function_points(parse_counted_values(attr("scalarOpacity"), 2, where + ": scalarOpacity"));
        if (e.find("gradientOpacity")) s.gradient_opacity = function_points(parse_counted_values(attr("gradientOpacity"), 2, where + ": gradientOpacity"));
        s.color = color_points(parse_counted_values(attr("colorTransfer"), 4, where + ": colorTransfer"));
        const double interpolation = scalar("interpolation", 1);
        if (interpolation != 0 && interpolation != 1 && interpolation != 2)
            throw InputError(where + ": attribute \"interpolation\" must be 0 (nearest), 1 (linear) or 2 (cubic)");
        s.interpolation = static_cast<int>(interpolation);
        s.shade = scalar("shade", 0) != 0;
        s.ambient = scalar("ambient", 0.1);
        s.diffuse = scalar("diffuse", 0.7);
        s.specular = scalar("specular", 0.2);
        s.specular_power = scalar("specularPower", 10);
        // The display range of Slicer's editor, unused in rendering; kept when it reads as two
        // numbers (Slicer's own CT-X-ray has "-250.0.0 1550.0").
        if (const std::string* r = e.find("effectiveRange"))
            if (const auto v = parse_doubles(*r, 2)) s.effective_range = *v;
        validate(s, where);
        out.push_back(std::move(s));
    }
    if (out.empty()) throw InputError(file + ": holds no <VolumeProperty> element (is it a Slicer presets.xml?)");
    return out;
}

std::string write_slicer_preset_element(const SeparableTf& s) {
    std::string e = "  <VolumeProperty name=\"" + xml_escape(s.name) + "\" interpolation=\"" + std::to_string(s.interpolation) + "\" shade=\"" +
                    (s.shade ? "1" : "0") + "\" diffuse=\"" + number(s.diffuse) + "\" ambient=\"" + number(s.ambient) + "\" specular=\"" +
                    number(s.specular) + "\" specularPower=\"" + number(s.specular_power) + "\" scalarOpacity=\"" + counted(flat(opacity_per_mm(s))) +
                    "\" gradientOpacity=\"" + counted(flat(gradient_or_one(s))) + "\" colorTransfer=\"" + counted(flat(s.color)) + "\"";
    if (s.effective_range.size() == 2) e += " effectiveRange=\"" + number(s.effective_range[0]) + " " + number(s.effective_range[1]) + "\"";
    return e + "/>\n";
}

}  // namespace vistf
