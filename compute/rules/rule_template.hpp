#pragma once
// A learned rule set as a reusable template (RULES.json): the attributes and how they were
// computed, the local-distribution window and bins, the selected rules (readable and by
// index), the thesis's refinement threshold, the refinement learned from the labels, what the
// learning volume looked like (to tell how well another volume fits), and where it was
// learned. Applying it to another volume of the same modality recomputes the attributes'
// scaling on that volume.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "compute/rules/rules.hpp"

namespace vistf {

/// The refinement (threshold t, n_sel2D) with the best Dice on the labelled slices, learned
/// with the rules: `rules apply` uses it by default, with or without labels.
struct LearnedRefinement {
    int threshold = 1;
    int sel2d = 0;               ///< 0: every 2-D component kept
    double labelled_dice = 0;    ///< on the learning volume's labelled slices
};

/// The learning volume as the rules saw it, for template_fit (template_fit.hpp).
struct TrainingProfile {
    /// Per attribute (in the template's order), the share of the non-background voxels in
    /// each value bin.
    std::vector<std::vector<double>> attribute_histograms;
    double target_share = 0;     ///< the refined target's share of the non-background voxels
};

struct RuleTemplate {
    AttributeParams attributes;
    FrequencyParams frequency;
    std::vector<Rule> rules;
    int mean_target = 1;          ///< round(mean n_fs over the labelled target voxels): the thesis's threshold
    double fitness = 0;           ///< eq. 5.2 of the rules on the learning samples
    std::optional<double> background_threshold;  ///< as given when learning (nullopt: Otsu on each volume)
    bool background_removal = true;
    std::optional<LearnedRefinement> refinement;  ///< absent in templates written before it was stored
    std::optional<TrainingProfile> training;      ///< likewise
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
