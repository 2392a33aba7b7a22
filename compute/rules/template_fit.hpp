#pragma once
// How well a rule template fits the volume it is applied to. Its rules select value bins of
// attributes scaled on each volume, so they transfer only where the new volume's attributes
// are distributed as the learning volume's were. Two measures, beside each other:
//   per attribute, the Jensen-Shannon divergence (base 2: 0 the same, 1 disjoint) between the
//   learning volume's and this volume's shares of non-background voxels per value bin;
//   the refined target's share of the non-background voxels, beside the learning volume's.
// Past either bound the target found is likely not the tissue the rules were learned on
// (measured in BENCHMARKS.md: a ch2 brain template on ch2 itself, on another T1 head, on CT).
#include <cstdint>
#include <string>
#include <vector>

#include "compute/rules/rule_template.hpp"

namespace vistf {

/// Above this divergence of any attribute, the fit is called poor.
inline constexpr double kTemplateFitMaxDivergence = 0.05;
/// The target's share may differ from the learning volume's by at most this factor either way.
inline constexpr double kTemplateFitMaxShareRatio = 2.0;

struct AttributeFit {
    RuleAttribute attribute = RuleAttribute::intensity;
    double js_divergence = 0;
};

struct TemplateFit {
    std::vector<AttributeFit> attributes;
    double target_share = 0;           ///< on this volume
    double training_target_share = 0;  ///< on the learning volume
    bool poor = false;                 ///< past a bound above
};

/// Per attribute c (byte c of `bins`), the share of the voxels outside `background` in each of
/// `value_bins` bins; all zeros where every voxel is background.
std::vector<std::vector<double>> attribute_histograms(const std::vector<std::uint32_t>& bins, const std::vector<std::uint8_t>& background, int attributes,
                                                      int value_bins);
/// The share of the voxels outside `background` that `target` marks (non-zero); 0 without any.
double target_share(const std::vector<std::uint8_t>& target, const std::vector<std::uint8_t>& background);

/// `histograms` and `share` of the volume the template is applied to; needs t.training.
TemplateFit template_fit(const RuleTemplate& t, const std::vector<std::vector<double>>& histograms, double share);
/// One sentence per bound passed, naming the attributes and the shares.
std::vector<std::string> template_fit_warnings(const TemplateFit& fit);

}  // namespace vistf
