#include "engine/tf/interop/niivue_colormap.hpp"

#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "engine/tf/interop/json_input.hpp"
#include "engine/util/errors.hpp"

namespace vistf {

NiivueColormap parse_niivue_colormap(std::string_view text, const std::string& file) { return niivue_colormap_from(parse_json_input(text, file), file); }

NiivueColormap niivue_colormap_from(const nlohmann::json& j, const std::string& file) {
    if (!j.is_object()) throw InputError(file + ": a niivue colormap is an object with R, G, B, A and I");
    NiivueColormap c;
    auto channel = [&](const char* key, std::vector<int>& out) {
        if (!j.contains(key) || !j[key].is_array()) throw InputError(file + ": \"" + key + "\" must be an array of integers 0..255");
        for (std::size_t k = 0; k < j[key].size(); ++k) {
            const auto& v = j[key][k];
            if (!v.is_number_integer() || v.get<std::int64_t>() < 0 || v.get<std::int64_t>() > 255)
                throw InputError(file + ": \"" + key + "\"[" + std::to_string(k) + "] must be an integer in 0..255");
            out.push_back(v.get<int>());
        }
    };
    channel("R", c.r);
    channel("G", c.g);
    channel("B", c.b);
    channel("I", c.index);
    if (j.contains("A")) channel("A", c.a);
    else c.a.assign(c.r.size(), 255);  // makeLut's default: opaque
    const std::size_t n = c.r.size();
    if (n < 2 || c.g.size() != n || c.b.size() != n || c.a.size() != n || c.index.size() != n)
        throw InputError(file + ": R, G, B, A and I must have the same length, at least 2 (R has " + std::to_string(n) + ")");
    if (c.index.front() != 0 || c.index.back() != 255) throw InputError(file + ": \"I\" must start at 0 and end at 255");
    for (std::size_t k = 1; k < n; ++k)
        if (c.index[k] <= c.index[k - 1]) throw InputError(file + ": \"I\" must ascend (I[" + std::to_string(k) + "] = " + std::to_string(c.index[k]) + ")");
    for (const char* key : {"min", "max"})
        if (j.contains(key)) {
            if (!j[key].is_number() || !std::isfinite(j[key].get<double>())) throw InputError(file + ": \"" + std::string(key) + "\" must be a number");
            (std::string(key) == "min" ? c.min : c.max) = j[key].get<double>();
        }
    if (c.min && c.max && !(*c.max > *c.min)) throw InputError(file + ": \"max\" must be above \"min\"");
    return c;
}

std::string write_niivue_colormap(const NiivueColormap& c) {
    nlohmann::ordered_json j;
    if (c.min) j["min"] = *c.min;
    if (c.max) j["max"] = *c.max;
    j["R"] = c.r;
    j["G"] = c.g;
    j["B"] = c.b;
    j["A"] = c.a;
    j["I"] = c.index;
    return j.dump(2) + "\n";
}

SeparableTf niivue_to_separable(const NiivueColormap& c, const std::string& name) {
    if (!c.min || !c.max)
        throw InputError(name + ": the colormap has no \"min\" and \"max\"; vistf needs the window in data units (add them to the file)");
    SeparableTf s;
    s.name = name;
    s.opacity_unit_mm.reset();
    for (std::size_t k = 0; k < c.index.size(); ++k) {
        const double x = *c.min + c.index[k] * (*c.max - *c.min) / 255.0;
        s.scalar_opacity.push_back({x, c.a[k] / 255.0});
        s.color.push_back({x, {c.r[k] / 255.0, c.g[k] / 255.0, c.b[k] / 255.0}});
    }
    validate(s, name);
    return s;
}

std::string niivue_apply_script(const std::string& file_name, const std::string& name, double gradient_exponent) {
    const std::string file = nlohmann::json(file_name).dump(), key = nlohmann::json(name).dump();
    char gamma[32];
    std::snprintf(gamma, sizeof gamma, "%.2f", gradient_exponent);
    return "// A vistf TF exported for niivue (vistf tf export --to niivue). In a page with a Niivue\n"
           "// instance `nv` and a volume loaded, serve " + file_name + " beside it and run:\n"
           "const cmap = await (await fetch(" + file + ")).json();\n"
           "nv.addColormap(" + key + ", cmap);\n"
           "nv.volumes[0].cal_min = cmap.min;  // the window the colormap spans, in data units\n"
           "nv.volumes[0].cal_max = cmap.max;\n"
           "nv.setColormap(nv.volumes[0].id, " + key + ");\n"
           "// The exponent that fits the TF's gradient axis best, under vistf's model of it:\n"
           "// opacity x (|grad| / the TF's gradient maximum)^exponent.\n"
           "nv.setGradientOpacity(" + gamma + ");\n";
}

}  // namespace vistf
