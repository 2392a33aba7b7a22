#include "compute/rules/rules.hpp"

#include <cstdio>
#include <stdexcept>

#include "engine/util/text.hpp"

namespace vistf {

namespace {

std::string number(double v) { return text::format_g(v, 4); }

}  // namespace

int rule_index(const RuleSpace& s, const Rule& r) { return (r.attribute * s.value_bins + r.value_bin) * s.frequency_bins + r.frequency_bin; }

Rule rule_at(const RuleSpace& s, int index) {
    if (index < 0 || index >= s.rule_count()) throw std::out_of_range("rule index");
    Rule r;
    r.frequency_bin = index % s.frequency_bins;
    const int group = index / s.frequency_bins;
    r.value_bin = group % s.value_bins;
    r.attribute = group / s.value_bins;
    return r;
}

std::string rule_text(const RuleSpace& s, const Rule& r) {
    const double v0 = static_cast<double>(r.value_bin) / s.value_bins, v1 = static_cast<double>(r.value_bin + 1) / s.value_bins;
    const double f0 = 100.0 * r.frequency_bin / s.frequency_bins, f1 = 100.0 * (r.frequency_bin + 1) / s.frequency_bins;
    return std::string("<") + attribute_title(s.attributes.at(static_cast<std::size_t>(r.attribute))) + ": [" + number(v0) + ", " + number(v1) +
           "]> and <Frequency: [" + number(f0) + "%, " + number(f1) + "%]> => target";
}

std::vector<std::uint32_t> rule_masks(const RuleSpace& s, const std::vector<Rule>& rules) {
    std::vector<std::uint32_t> masks(static_cast<std::size_t>(s.groups()), 0u);
    for (const Rule& r : rules) masks[static_cast<std::size_t>(r.attribute * s.value_bins + r.value_bin)] |= 1u << r.frequency_bin;
    return masks;
}

int satisfied_rules(const RuleSpace& s, const std::uint8_t* signature, const std::vector<Rule>& rules) {
    int n = 0;
    for (const Rule& r : rules) n += signature[r.attribute * s.value_bins + r.value_bin] == r.frequency_bin;
    return n;
}

}  // namespace vistf
