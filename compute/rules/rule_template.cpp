#include "compute/rules/rule_template.hpp"

#include <cmath>

#include "compute/rules/slice_labels.hpp"
#include "engine/io/bytes.hpp"
#include "engine/util/atomic_file.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/json_fields.hpp"

namespace vistf {

namespace {

constexpr const char* kFormat = "vistf-rules";

int small_int(const JsonFields& f, const char* key, int lo, int hi) {
    const auto v = f.count(key, static_cast<std::size_t>(hi));
    if (static_cast<int>(v) < lo) throw InputError(f.name + ": \"" + key + "\" must be an integer in " + std::to_string(lo) + ".." + std::to_string(hi));
    return static_cast<int>(v);
}

LearnedRefinement parse_refinement(const JsonFields& f, const RuleSpace& space) {
    if (!f.j.is_object()) throw InputError(f.name + ": \"refinement\" must be an object");
    LearnedRefinement r;
    r.threshold = small_int(f, "threshold", 1, space.groups());
    r.sel2d = small_int(f, "sel2d", 0, 1000);
    r.labelled_dice = f.number("labelled_dice");
    if (r.labelled_dice < 0 || r.labelled_dice > 1) throw InputError(f.name + ": \"labelled_dice\" must lie in [0, 1]");
    return r;
}

TrainingProfile parse_training(const JsonFields& f, const RuleTemplate& t) {
    if (!f.j.is_object()) throw InputError(f.name + ": \"training\" must be an object");
    TrainingProfile p;
    const JsonFields h{f.at("attribute_histograms"), f.name};
    for (const auto a : t.attributes.attributes) {
        const auto bins = h.numbers(attribute_name(a), static_cast<std::size_t>(t.frequency.value_bins));
        double sum = 0;
        for (const double b : bins) {
            if (b < 0) throw InputError(f.name + ": \"attribute_histograms\" must hold shares in [0, 1]");
            sum += b;
        }
        if (std::abs(sum - 1) > 1e-3) throw InputError(f.name + ": the \"" + attribute_name(a) + "\" histogram must sum to 1");
        p.attribute_histograms.push_back(bins);
    }
    p.target_share = f.number("target_share");
    if (p.target_share < 0 || p.target_share > 1) throw InputError(f.name + ": \"target_share\" must lie in [0, 1]");
    return p;
}

}  // namespace

nlohmann::json to_json(const RuleTemplate& t) {
    std::vector<std::string> names;
    for (const auto a : t.attributes.attributes) names.emplace_back(attribute_name(a));
    const RuleSpace space = t.space();
    auto rules = nlohmann::json::array();
    for (const Rule& r : t.rules)
        rules.push_back({{"attribute", names[static_cast<std::size_t>(r.attribute)]}, {"value_bin", r.value_bin}, {"frequency_bin", r.frequency_bin},
                         {"text", rule_text(space, r)}});
    nlohmann::json j = {{"format", kFormat},
            {"version", 1},
            {"attributes", names},
            {"std_window", t.attributes.std_window},
            {"size_steps", t.attributes.size_steps},
            {"size_tolerance", t.attributes.size_tolerance},
            {"value_bins", t.frequency.value_bins},
            {"frequency_bins", t.frequency.frequency_bins},
            {"window", t.frequency.window},
            {"depth", t.frequency.depth},
            {"axis", std::string(1, "xyz"[t.frequency.axis])},
            {"background_removal", t.background_removal},
            {"background_threshold", t.background_threshold ? nlohmann::json(*t.background_threshold) : nlohmann::json(nullptr)},
            {"mean_target", t.mean_target},
            {"fitness", t.fitness},
            {"selected_rules", rules},
            {"provenance", t.provenance}};
    if (t.refinement)
        j["refinement"] = {{"threshold", t.refinement->threshold}, {"sel2d", t.refinement->sel2d}, {"labelled_dice", t.refinement->labelled_dice}};
    if (t.training) {
        nlohmann::json h = nlohmann::json::object();
        for (std::size_t a = 0; a < names.size() && a < t.training->attribute_histograms.size(); ++a) h[names[a]] = t.training->attribute_histograms[a];
        j["training"] = {{"attribute_histograms", h}, {"target_share", t.training->target_share}};
    }
    return j;
}

RuleTemplate parse_rule_template(const nlohmann::json& j, const std::string& name) {
    const JsonFields f{j, name};
    if (!j.is_object() || !j.contains("format") || !j.at("format").is_string() || j.at("format").get<std::string>() != kFormat)
        throw InputError(name + ": not a vistf rule template (\"format\" is not \"vistf-rules\")");
    if (f.count("version", 1000) != 1) throw InputError(name + ": rule template version " + std::to_string(f.count("version", 1000)) + " is not supported (1)");
    RuleTemplate t;
    const auto& names = f.at("attributes");
    if (!names.is_array()) throw InputError(name + ": \"attributes\" must be an array of names");
    std::string list;
    for (const auto& n : names) {
        if (!n.is_string()) throw InputError(name + ": \"attributes\" must be an array of names");
        list += (list.empty() ? "" : ",") + n.get<std::string>();
    }
    try {
        t.attributes.attributes = parse_attributes(list);
        const auto w = f.numbers("std_window", 3);
        for (int k = 0; k < 3; ++k) {
            if (!(w[k] >= 1 && w[k] <= 15) || w[k] != std::floor(w[k])) throw InputError(name + ": \"std_window\" must hold odd integers 1..15");
            t.attributes.std_window[k] = static_cast<int>(w[k]);
        }
        t.attributes.size_steps = small_int(f, "size_steps", 1, 64);
        t.attributes.size_tolerance = f.number("size_tolerance");
        t.frequency.value_bins = small_int(f, "value_bins", 2, 16);
        t.frequency.frequency_bins = small_int(f, "frequency_bins", 2, 32);
        t.frequency.window = small_int(f, "window", 1, 31);
        t.frequency.depth = small_int(f, "depth", 1, 31);
        t.frequency.axis = parse_axis(f.text("axis"));
        validate(t.attributes);
        validate(t.frequency);
    } catch (const InputError&) {
        throw;
    } catch (const Error& e) {
        throw InputError(name + ": " + e.what());
    }
    if (t.attributes.attributes.size() * static_cast<std::size_t>(t.frequency.value_bins) > 64)
        throw InputError(name + ": attributes x value_bins must be at most 64");
    const auto& bg = f.at("background_removal");
    if (!bg.is_boolean()) throw InputError(name + ": \"background_removal\" must be true or false");
    t.background_removal = bg.get<bool>();
    if (!f.at("background_threshold").is_null()) t.background_threshold = f.number("background_threshold");
    const RuleSpace space = t.space();
    t.mean_target = small_int(f, "mean_target", 0, space.groups());
    t.fitness = f.number("fitness");
    const auto& rules = f.at("selected_rules");
    if (!rules.is_array()) throw InputError(name + ": \"selected_rules\" must be an array");
    for (const auto& r : rules) {
        const JsonFields rf{r, name};
        const std::string a = rf.text("attribute");
        int index = -1;
        for (std::size_t k = 0; k < t.attributes.attributes.size(); ++k)
            if (a == attribute_name(t.attributes.attributes[k])) index = static_cast<int>(k);
        if (index < 0) throw InputError(name + ": a rule names attribute \"" + a + "\", which the template does not list");
        Rule rule{index, small_int(rf, "value_bin", 0, space.value_bins - 1), small_int(rf, "frequency_bin", 0, space.frequency_bins - 1)};
        for (const Rule& q : t.rules)
            if (q == rule) throw InputError(name + ": a rule is listed twice");
        t.rules.push_back(rule);
    }
    if (t.rules.empty()) throw InputError(name + ": the template selects no rule");
    if (j.contains("refinement")) t.refinement = parse_refinement(JsonFields{j.at("refinement"), name}, space);
    if (j.contains("training")) t.training = parse_training(JsonFields{j.at("training"), name}, t);
    if (j.contains("provenance") && j.at("provenance").is_object()) t.provenance = j.at("provenance");
    return t;
}

RuleTemplate parse_rule_template_text(std::string_view text, const std::string& name) {
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
        throw InputError(name + ": not valid JSON (" + e.what() + ")");
    }
    return parse_rule_template(j, name);
}

RuleTemplate load_rule_template(const std::filesystem::path& path) {
    const io::Bytes bytes = io::read_file(path);
    return parse_rule_template_text(io::as_text(bytes), path.string());
}

void save_rule_template(const std::filesystem::path& path, const RuleTemplate& t) { write_file_atomically(path, to_json(t).dump(2) + "\n"); }

}  // namespace vistf
