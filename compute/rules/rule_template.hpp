#pragma once
// A learned rule set as a reusable template (RULES.json): the attributes and how they were
// computed, the local-distribution window and bins, the selected rules (readable and by
// index), the thesis's refinement threshold, and where it was learned. Applying it to another
// volume of the same modality recomputes the attributes' scaling on that volume.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "compute/rules/rules.hpp"

namespace vistf {

struct RuleTemplate {
    AttributeParams attributes;
    FrequencyParams frequency;
    std::vector<Rule> rules;
    int mean_target = 1;          ///< round(mean n_fs over the labelled target voxels): the thesis's threshold
    double fitness = 0;           ///< eq. 5.2 of the rules on the learning samples
    std::optional<double> background_threshold;  ///< as given when learning (nullopt: Otsu on each volume)
    bool background_removal = true;
    nlohmann::json provenance = nlohmann::json::object();  ///< source, slices, seed, ...

    RuleSpace space() const { return {attributes.attributes, frequency.value_bins, frequency.frequency_bins}; }
};

nlohmann::json to_json(const RuleTemplate& t);
/// Throws InputError naming `name` for anything malformed or out of range.
RuleTemplate parse_rule_template(const nlohmann::json& j, const std::string& name);
RuleTemplate parse_rule_template_text(std::string_view text, const std::string& name);
RuleTemplate load_rule_template(const std::filesystem::path& path);
/// Writes atomically.
void save_rule_template(const std::filesystem::path& path, const RuleTemplate& t);

}  // namespace vistf
