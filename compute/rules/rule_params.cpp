#include "compute/rules/rule_params.hpp"

#include <algorithm>

#include "compute/rules/slice_labels.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"

// The rule-enhanced TF's parameters: names, parsing and ranges (host-only, so that the
// template parser and its fuzz target need no GPU code).
namespace vistf {

namespace {

constexpr const char* kNames[] = {"int", "gmag", "std", "size"};
constexpr const char* kTitles[] = {"Intensity", "Gradient", "StdDev", "Size"};

}  // namespace

const char* attribute_name(RuleAttribute a) { return kNames[static_cast<int>(a)]; }
const char* attribute_title(RuleAttribute a) { return kTitles[static_cast<int>(a)]; }

std::vector<RuleAttribute> parse_attributes(const std::string& list) {
    std::vector<RuleAttribute> out;
    for (const auto& part : text::split(list, ",")) {
        const auto* it = std::find_if(std::begin(kNames), std::end(kNames), [&](const char* n) { return part == n; });
        if (it == std::end(kNames)) throw InvalidParameter("attributes", "\"" + std::string(part) + "\"", "a list of int, gmag, std, size");
        const auto a = static_cast<RuleAttribute>(it - std::begin(kNames));
        if (std::find(out.begin(), out.end(), a) != out.end()) throw InvalidParameter("attributes", "\"" + list + "\"", "each attribute once");
        out.push_back(a);
    }
    if (out.empty()) throw InvalidParameter("attributes", "\"" + list + "\"", "at least one of int, gmag, std, size");
    return out;
}

void validate(const AttributeParams& p) {
    if (p.attributes.empty() || p.attributes.size() > kRuleAttributeCount) throw InvalidParameter("attributes", p.attributes.size(), "1..4 attributes");
    for (const int s : p.std_window)
        if (s < 1 || s > 15 || s % 2 == 0) throw InvalidParameter("std-window", s, "odd sides 1..15");
    if (p.size_steps < 1 || p.size_steps > 64) throw InvalidParameter("size-steps", p.size_steps, "1..64");
    if (!(p.size_tolerance > 0 && p.size_tolerance <= 1)) throw InvalidParameter("size-tolerance", p.size_tolerance, "(0, 1]");
}

void validate(const FrequencyParams& p) {
    if (p.value_bins < 2 || p.value_bins > 16) throw InvalidParameter("value-bins", p.value_bins, "2..16");
    if (p.frequency_bins < 2 || p.frequency_bins > 32) throw InvalidParameter("frequency-bins", p.frequency_bins, "2..32");
    if (p.window < 1 || p.window > 31 || p.window % 2 == 0) throw InvalidParameter("window", p.window, "an odd side 1..31");
    if (p.depth < 1 || p.depth > 31 || p.depth % 2 == 0) throw InvalidParameter("window", p.depth, "an odd depth 1..31");
    if (p.axis < 0 || p.axis > 2) throw InvalidParameter("axis", p.axis, "x, y or z");
}

std::array<int, 3> window_radii(const FrequencyParams& p) {
    std::array<int, 3> r{p.window / 2, p.window / 2, p.window / 2};
    r[p.axis] = p.depth / 2;
    return r;
}

std::vector<std::size_t> parse_slices(const std::string& text) {
    std::vector<std::size_t> out;
    for (const auto& part : text::split(text, ",")) {
        const auto v = text::parse_int(std::string(part));
        if (!v || *v < 0 || *v > 1000000) throw OptionError("{slices} takes slice indices separated by commas, got \"" + literal_in_option_words(text) + "\"");
        out.push_back(static_cast<std::size_t>(*v));
    }
    if (out.empty()) throw OptionError("{slices} takes slice indices separated by commas, got \"" + literal_in_option_words(text) + "\"");
    return out;
}

int parse_axis(const std::string& text) {
    if (text == "x") return 0;
    if (text == "y") return 1;
    if (text == "z") return 2;
    throw OptionError("{axis} must be x, y or z, got \"" + literal_in_option_words(text) + "\"");
}

}  // namespace vistf
