#include "engine/tf/presets.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "engine/tf/interop/foreign_tf.hpp"
#include "engine/tf/tf_widgets.hpp"

#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"
#include "engine/volume/volume_stats.hpp"

namespace vistf {

const std::map<std::string, std::string>& embedded_presets();  // generated

namespace {

std::optional<nlohmann::json> preset_json(const std::string& name) {
    const auto& p = embedded_presets();
    const auto it = p.find(name);
    if (it == p.end()) return std::nullopt;
    return nlohmann::json::parse(it->second);
}

std::string number(double v) { return text::format_g(v, 4); }

// The "hounsfield" block: control points at HU values, or 2-D widgets whose intensity
// centre and half width are in HU (gradient in fractions of its "auto" maximum), over a
// fixed HU domain.
TransferFunction hounsfield_form(const nlohmann::json& preset, const std::string& name) {
    const auto& h = preset.at("hounsfield");
    const double lo = h.at("domain")[0].get<double>(), hi = h.at("domain")[1].get<double>();
    const auto bins = preset.at("resolution").get<std::array<std::uint32_t, 2>>();
    TransferFunction tf;
    if (h.contains("widgets")) {
        nlohmann::json widgets = h.at("widgets");
        for (auto& w : widgets) {
            w["centre"][0] = (w.at("centre")[0].get<double>() - lo) / (hi - lo);
            w["half_size"][0] = w.at("half_size")[0].get<double>() / (hi - lo);
        }
        tf = from_widgets(parse_widgets(widgets, "preset " + name), bins[0], bins[1]);
    } else {
        std::vector<ControlPoint> points;
        for (const auto& p : h.at("control_points"))
            points.push_back({(p.at("hu").get<double>() - lo) / (hi - lo), parse_tf_rgba(p.at("rgba"), "preset " + name)});
        tf = from_control_points(points, bins[0]);
        tf.control_points = h.at("control_points");
    }
    tf.intensity_domain = std::array<double, 2>{lo, hi};
    tf.provenance = preset.at("provenance");
    return tf;
}

}  // namespace

TfUnits parse_tf_units(const std::string& s) {
    if (s == "auto") return TfUnits::automatic;
    if (s == "hu") return TfUnits::hounsfield;
    if (s == "range") return TfUnits::range;
    throw UsageError("--tf-units must be auto, hu or range, got \"" + s + "\"");
}

std::vector<std::string> preset_names() {
    std::vector<std::string> names;
    for (const auto& [name, text] : embedded_presets()) names.push_back(name);
    return names;
}

std::optional<TransferFunction> find_preset(const std::string& name) {
    const auto j = preset_json(name);
    if (!j) return std::nullopt;
    return parse_transfer_function(*j, "preset " + name);
}

bool looks_like_hounsfield(const Volume& volume, const ValueRange& range) {
    if (volume.modality == "CT") return true;
    return range.min <= -900 && range.max >= 300;
}

std::optional<TransferFunction> fit_preset(const std::string& name, const Volume& volume, TfUnits units) {
    const auto j = preset_json(name);
    if (!j) return std::nullopt;
    const ValueRange range = value_range(volume);
    const std::string span = number(range.min) + " .. " + number(range.max);
    if (j->contains("hounsfield") && units != TfUnits::range) {
        const bool hu = looks_like_hounsfield(volume, range);
        if (hu || units == TfUnits::hounsfield) {
            TransferFunction tf = hounsfield_form(*j, name);
            tf.provenance["fit"] = {{"units", "hounsfield"},
                                    {"reason", units == TfUnits::hounsfield ? "forced by --tf-units hu"
                                               : volume.modality == "CT" ? "DICOM modality CT"
                                                                          : "values " + span + " read as HU (air near -1000)"}};
            return tf;
        }
    }
    TransferFunction tf = parse_transfer_function(*j, "preset " + name);
    if (j->contains("foreground_percentiles") && units != TfUnits::range) {
        const auto levels = j->at("foreground_percentiles").get<std::vector<double>>();
        const Foreground fg = foreground_percentiles(volume, levels, range);
        if (fg.voxels > 0 && fg.percentiles[1] > fg.percentiles[0]) {
            tf.intensity_domain = std::array<double, 2>{fg.percentiles[0], fg.percentiles[1]};
            tf.provenance["fit"] = {{"units", "foreground_percentiles"},
                                    {"percentiles", levels},
                                    {"values", fg.percentiles},
                                    {"foreground_threshold", fg.threshold},
                                    {"reason", "the " + number(levels[0]) + "th to " + number(levels[1]) + "th percentiles of the " +
                                                   std::to_string(fg.voxels) + " voxels above Otsu's threshold " + number(fg.threshold)}};
            return tf;
        }
    }
    tf.provenance["fit"] = {{"units", "range"},
                            {"reason", units == TfUnits::range ? "forced by --tf-units range"
                                       : j->contains("hounsfield") ? "values " + span + " do not read as HU: fractions of the range"
                                                                   : "fractions of the value range " + span}};
    return tf;
}

namespace {
[[noreturn]] void throw_neither_file_nor_preset(const std::string& path_or_name) {
    std::string names;
    for (const auto& n : preset_names()) names += " " + n;
    throw UsageError("--tf \"" + path_or_name + "\" is neither a file nor a preset (presets:" + names + ")");
}
}  // namespace

TfChoice choose_tf(const std::string& path_or_name) {
    TfChoice c;
    c.argument = path_or_name;
    std::error_code ec;
    if (auto foreign = load_foreign_tf(path_or_name)) c.file = std::move(foreign);
    else if (std::filesystem::exists(path_or_name, ec)) c.file = load_transfer_function(path_or_name);
    else if (preset_json(path_or_name)) c.preset = path_or_name;
    else throw_neither_file_nor_preset(path_or_name);
    return c;
}

TransferFunction TfChoice::for_volume(const Volume& volume, TfUnits units) const {
    if (file) return gradient_in_mm(*file, volume.spacing);
    if (auto tf = fit_preset(preset, volume, units)) return *tf;
    throw_neither_file_nor_preset(preset);  // not reached: choose_tf checked the name
}

std::vector<std::string> tf_fit_warnings(const TfChoice& choice, const TransferFunction& tf, const Volume& volume, const std::string& volume_name,
                                         TfUnits units) {
    std::vector<std::string> out;
    const ValueRange range = value_range(volume);
    const std::string values = volume_name + "'s values " + number(range.min) + " .. " + number(range.max);
    auto presets_with = [](const char* key) {
        std::string names;
        for (const auto& n : preset_names())
            if (preset_json(n)->contains(key)) names += (names.empty() ? "" : ", ") + n;
        return names;
    };
    if (!choice.preset.empty() && units == TfUnits::automatic) {
        const auto j = preset_json(choice.preset);
        const bool hu = looks_like_hounsfield(volume, range);
        if (j && j->contains("hounsfield") && !hu)
            out.push_back("preset " + choice.preset + " is made for CT in Hounsfield units, but " + values +
                          " do not read as HU, so it was fitted to fractions of the range and may show other tissue; presets made for "
                          "such data: " + presets_with("foreground_percentiles") + " (--tf-units hu forces HU)");
        if (j && j->contains("foreground_percentiles") && hu)
            out.push_back("preset " + choice.preset + " is made for MR, but " + values + " read as CT in Hounsfield units; presets made for CT: " +
                          presets_with("hounsfield"));
    }
    if (choice.file && units != TfUnits::automatic)
        out.push_back("--tf-units applies to presets; the TF file " + choice.argument + " keeps its own units");
    if (choice.file && tf.intensity_domain && range.max > range.min) {
        const auto [lo, hi] = *tf.intensity_domain;
        const double common = std::max(0.0, std::min(hi, range.max) - std::max(lo, range.min));
        const double of_tf = common / (hi - lo), of_volume = common / (range.max - range.min);
        if (of_tf < 0.25 || of_volume < 0.25) {
            char share[96];
            std::snprintf(share, sizeof share, "they share %.0f%% of the TF's span and %.0f%% of the volume's range", 100 * of_tf, 100 * of_volume);
            out.push_back("the TF " + choice.argument + " spans " + number(lo) + " .. " + number(hi) + " (its own units, never stretched) and " + values +
                          ": " + share + "; was it made for other data?");
        }
    }
    return out;
}

TransferFunction load_tf_for(const std::string& path_or_name, const Volume& volume, TfUnits units) {
    return choose_tf(path_or_name).for_volume(volume, units);
}

TransferFunction load_tf_or_preset(const std::string& path_or_name) {
    std::error_code ec;
    if (auto foreign = load_foreign_tf(path_or_name)) return *foreign;
    if (std::filesystem::exists(path_or_name, ec)) return load_transfer_function(path_or_name);
    if (auto tf = find_preset(path_or_name)) return *tf;
    throw_neither_file_nor_preset(path_or_name);
}

}  // namespace vistf
