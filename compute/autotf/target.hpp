#pragma once
// Target visibility q(b) over the 256 x 16 IGM bins (Wang, Chapter 3, eqs. 3.7-3.9):
// self-information I(b) = -log p_occ(b) times the bin's intensity or gradient magnitude
// (or, for comparison, Ruiz et al.'s occurrence-weighted variants), zero where the
// occurrence is below a threshold, optionally times a Gaussian prior on intensity.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace vistf {

enum class TargetStrategy { int_, gmag, occ_int, occ_gmag };

/// "int", "gmag", "occ-int", "occ-gmag"; nullopt for anything else.
std::optional<TargetStrategy> parse_target_strategy(const std::string& name);

struct TargetParams {
    TargetStrategy strategy = TargetStrategy::int_;
    double threshold = 1e-5;  ///< bins with occurrence < threshold x voxels get q = 0
    std::optional<double> prior_intensity;  ///< int_u in 0 ... 255 (intensity bins)
    double prior_sigma = 20;                ///< in intensity bins
};

/// `occurrence` holds voxel counts per bin (intensity fastest, `intensity_bins` wide).
/// int(b) and gmag(b) are the bin centres normalised to (0, 1). Returns q summing to 1,
/// or all zeros when no bin qualifies.
std::vector<double> target_visibility(const std::vector<double>& occurrence, std::uint32_t intensity_bins, const TargetParams& params);

/// The initial TF of the optimisation, and the prop-int / prop-gmag baselines (Fig. 3.4 e, f):
/// opacity 0.5 x the bin's normalised intensity (or gradient magnitude) per reference
/// length; empty bins transparent.
std::vector<float> proportional_opacity(const std::vector<double>& occurrence, std::uint32_t intensity_bins, bool by_gradient);

}  // namespace vistf
