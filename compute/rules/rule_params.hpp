#pragma once
// The rule-enhanced TF's parameters and the learning samples' form, host-only (the GA, the
// refinement and the template parser use them without the GPU code): which attributes and how
// they are computed (attributes.hpp), the local distributions' bins and window
// (local_frequency.hpp), and the signatures those produce.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace vistf {

enum class RuleAttribute : std::uint32_t { intensity, gradient, std_dev, size };
inline constexpr int kRuleAttributeCount = 4;
/// The command line's names: int gmag std size.
const char* attribute_name(RuleAttribute a);
/// Readable names for rules: Intensity, Gradient, StdDev, Size.
const char* attribute_title(RuleAttribute a);
/// A comma-separated list of names; throws InvalidParameter ("attributes") on unknown or repeated names.
std::vector<RuleAttribute> parse_attributes(const std::string& list);

struct AttributeParams {
    std::vector<RuleAttribute> attributes{RuleAttribute::intensity, RuleAttribute::gradient, RuleAttribute::std_dev, RuleAttribute::size};
    std::array<int, 3> std_window{5, 5, 3};  ///< odd sides in x, y, z, 1..15
    int size_steps = 10;                     ///< 1..64
    double size_tolerance = 0.1;             ///< of the value range, (0, 1]
};
/// Throws InvalidParameter naming the option out of range.
void validate(const AttributeParams& params);

struct FrequencyParams {
    int value_bins = 10;      ///< n_v, 2..16
    int frequency_bins = 10;  ///< n_f, 2..32
    int window = 11;          ///< side in the slice, odd 1..31
    int depth = 1;            ///< side across the slices, odd 1..31
    int axis = 2;             ///< the slices' normal: 0 x, 1 y, 2 z
};
/// Throws InvalidParameter naming the option out of range.
void validate(const FrequencyParams& params);
/// The window's half-sides along x, y, z.
std::array<int, 3> window_radii(const FrequencyParams& params);

struct Signatures {
    int groups = 0;                      ///< attributes x n_v
    std::vector<std::uint8_t> intervals; ///< rows x groups
    const std::uint8_t* row(std::size_t r) const { return intervals.data() + r * static_cast<std::size_t>(groups); }
};

}  // namespace vistf
