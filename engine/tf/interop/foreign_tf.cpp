#include "engine/tf/interop/foreign_tf.hpp"

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "engine/io/bytes.hpp"
#include "engine/tf/interop/json_input.hpp"
#include "engine/tf/interop/niivue_colormap.hpp"
#include "engine/tf/interop/paraview_preset.hpp"
#include "engine/tf/interop/slicer_files.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"

namespace vistf {

using namespace text;

namespace {

bool ends_with(const std::string& s, std::string_view suffix) {
    return s.size() >= suffix.size() && lower(std::string_view(s).substr(s.size() - suffix.size())) == suffix;
}

bool is_file(const std::string& p) {
    std::error_code ec;
    return std::filesystem::is_regular_file(p, ec);
}

const SeparableTf& pick(const std::vector<SeparableTf>& all, const std::string& name, const std::string& file) {
    if (name.empty() && all.size() == 1) return all.front();
    std::string names;
    for (const auto& s : all) names += (names.empty() ? "" : ", ") + s.name;
    if (name.empty()) throw InputError(file + " holds " + std::to_string(all.size()) + " presets; name one as " + file + ":NAME (" + names + ")");
    for (const auto& s : all)
        if (s.name == name) return s;
    std::string hint;
    for (const auto& s : all)
        if (lower(s.name) == lower(name)) hint = " Did you mean \"" + s.name + "\"? (names are case-sensitive)";
    throw InputError(file + " has no preset \"" + name + "\"." + hint + " It has " + names + " (vistf tf list " + file + ")");
}

TransferFunction imported(const SeparableTf& s, const std::string& format, const std::string& file) {
    TransferFunction tf = sample_separable(s);
    tf.provenance = {{"method", "imported"}, {"imported", {{"format", format}, {"file", file}, {"name", s.name}, {"functions", to_json(s)}}}};
    return tf;
}

// Which tool wrote a .json: Slicer's .vp.json, a ParaView preset list or a niivue colormap.
// nullopt: none of them (a vistf TF, read by load_transfer_function).
std::optional<std::string> json_kind(const nlohmann::json& j) {
    if (j.is_object() && j.contains("volumeProperties")) return "slicer-json";
    if (j.is_array() || (j.is_object() && j.contains("RGBPoints"))) return "paraview";
    if (j.is_object() && j.contains("R") && j.contains("I")) return "niivue";
    return std::nullopt;
}

std::optional<TransferFunction> load_file(const std::string& file, const std::string& name) {
    const io::Bytes bytes = io::read_file(file);
    const std::string_view text = io::as_text(bytes);
    if (ends_with(file, ".vp")) {
        if (!name.empty()) throw InputError(file + ": a .vp file holds one volume property; drop \":" + name + "\"");
        return imported(parse_slicer_vp(text, file), "slicer-vp", file);
    }
    if (ends_with(file, ".xml") || ends_with(file, ".mrml")) {
        const auto presets = parse_slicer_presets(text, file);
        return imported(pick(presets, name, file), "slicer-presets", file);
    }
    if (!ends_with(file, ".json")) return std::nullopt;
    const nlohmann::json j = parse_json_input(text, file);  // once: the kind, then the reader
    const auto kind = json_kind(j);
    if (!kind) return std::nullopt;
    if (*kind == "slicer-json") {
        if (!name.empty()) throw InputError(file + ": a .vp.json is read as one volume property; drop \":" + name + "\"");
        return imported(slicer_vp_json_from(j, file), *kind, file);
    }
    if (*kind == "paraview") {
        const auto presets = paraview_presets_from(j, file);
        const SeparableTf& s = pick(presets, name, file);
        if (s.scalar_opacity.empty())
            throw InputError(file + ": preset \"" + s.name + "\" has no opacity \"Points\": a colour map alone is no transfer function (save it with its opacity in ParaView)");
        return imported(s, *kind, file);
    }
    if (!name.empty()) throw InputError(file + ": a niivue colormap holds one map; drop \":" + name + "\"");
    SeparableTf s = niivue_to_separable(niivue_colormap_from(j, file), file);
    return imported(s, *kind, file);
}

}  // namespace

std::optional<TransferFunction> load_foreign_tf(const std::string& argument) {
    if (is_file(argument)) return load_file(argument, "");
    // FILE:NAME, the name being everything after the last ':' (preset names have none).
    const auto colon = argument.rfind(':');
    if (colon == std::string::npos || colon == 0) return std::nullopt;
    const std::string file = argument.substr(0, colon), name = argument.substr(colon + 1);
    if (!is_file(file) || name.empty()) return std::nullopt;
    if (!ends_with(file, ".xml") && !ends_with(file, ".mrml") && !ends_with(file, ".json"))
        throw InputError(argument + ": only a Slicer presets.xml or a ParaView preset .json holds named presets");
    auto tf = load_file(file, name);
    if (!tf) throw InputError(file + ": is no ParaView preset file, so \":" + name + "\" names nothing in it");
    return tf;
}

std::optional<ImportedFunctions> imported_functions(const TransferFunction& tf_in, const std::array<double, 3>& spacing) {
    const auto& prov = tf_in.provenance;
    if (!prov.is_object() || !prov.contains("imported")) return std::nullopt;
    const auto& imp = prov["imported"];
    if (!imp.is_object() || !imp.contains("functions") || !imp.contains("format") || !imp["format"].is_string()) return std::nullopt;
    ImportedFunctions out;
    out.format = imp["format"].get<std::string>();
    try {
        out.functions = separable_from_json(imp["functions"], "the imported functions");
        validate(out.functions, "the imported functions", out.format != "paraview");
        const TransferFunction tf = gradient_in_mm(tf_in, spacing);
        const TransferFunction again = gradient_in_mm(sample_separable(out.functions), spacing);
        if (again.bin_count() != tf.bin_count() || again.intensity_domain != tf.intensity_domain || again.gradient_max != tf.gradient_max ||
            again.opacity_unit_mm != tf.opacity_unit_mm)
            return std::nullopt;
        for (std::size_t b = 0; b < tf.rgba.size(); ++b)
            for (int c = 0; c < 4; ++c)
                if (std::abs(again.rgba[b][c] - tf.rgba[b][c]) > 1e-6f) return std::nullopt;
    } catch (const InputError&) {
        return std::nullopt;  // provenance edited by hand: the table is what the TF is
    }
    return out;
}

std::vector<ForeignPreset> foreign_presets(const std::string& file) {
    const io::Bytes bytes = io::read_file(file);
    const std::string_view text = io::as_text(bytes);
    std::vector<SeparableTf> all;
    if (ends_with(file, ".xml") || ends_with(file, ".mrml")) {
        all = parse_slicer_presets(text, file);
    } else {
        const nlohmann::json j = parse_json_input(text, file);
        if (json_kind(j) != "paraview") throw InputError(file + ": neither a Slicer presets.xml nor a ParaView preset file");
        all = paraview_presets_from(j, file);
    }
    std::vector<ForeignPreset> out;
    for (const auto& s : all) out.push_back({s.name, !s.scalar_opacity.empty()});
    return out;
}

TransferFunction import_foreign_tf(const std::string& argument) {
    const std::string file = tf_argument_file(argument);
    std::error_code ec;
    if (!std::filesystem::exists(file, ec)) throw InputError(file + ": no such file");
    auto tf = load_foreign_tf(argument);
    if (!tf) throw InputError(file + ": not a Slicer .vp, .vp.json or presets.xml, a ParaView preset or a niivue colormap");
    return std::move(*tf);
}

std::string tf_argument_file(const std::string& argument) {
    if (is_file(argument)) return argument;
    const auto colon = argument.rfind(':');
    if (colon != std::string::npos && colon > 0 && is_file(argument.substr(0, colon))) return argument.substr(0, colon);
    return argument;
}

}  // namespace vistf
