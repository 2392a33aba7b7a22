#pragma once
// Rules of the rule-enhanced TF (Wang, Chapter 5): (attribute, value bin, frequency interval)
// => target, read "<Intensity: [0, 0.1]> and <Frequency: [10%, 20%]> => target": the fraction
// of the voxel's neighbourhood whose attribute lies in the value range falls in the frequency
// range. With n_a attributes and n_v, n_f bins there are n_a n_v n_f rules; a voxel satisfies
// exactly one per (attribute, value bin) group (local_frequency.hpp).
#include <cstdint>
#include <string>
#include <vector>

#include "compute/rules/rule_params.hpp"

namespace vistf {

struct RuleSpace {
    std::vector<RuleAttribute> attributes;
    int value_bins = 10, frequency_bins = 10;
    int groups() const { return static_cast<int>(attributes.size()) * value_bins; }
    int rule_count() const { return groups() * frequency_bins; }
};

struct Rule {
    int attribute = 0;  ///< index into RuleSpace::attributes
    int value_bin = 0, frequency_bin = 0;
    bool operator==(const Rule&) const = default;
};

/// Rule index = (attribute x n_v + value bin) x n_f + frequency bin.
int rule_index(const RuleSpace& space, const Rule& rule);
Rule rule_at(const RuleSpace& space, int index);
/// "<Intensity: [0, 0.1]> and <Frequency: [10%, 20%]> => target"
std::string rule_text(const RuleSpace& space, const Rule& rule);
/// Per group, the bit mask of selected frequency intervals (rule_counts' input).
std::vector<std::uint32_t> rule_masks(const RuleSpace& space, const std::vector<Rule>& rules);
/// n_s(row): how many of `rules` the signature row satisfies.
int satisfied_rules(const RuleSpace& space, const std::uint8_t* signature, const std::vector<Rule>& rules);

}  // namespace vistf
