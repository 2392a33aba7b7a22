#pragma once
// Fixation maps as the MIT saliency benchmark builds them (thesis section 6.1): a binary
// map of fixated pixels per participant, summed over participants, blurred by Torralba's
// Gaussian low-pass (antonioGaussian) with a cut-off of `fc` cycles per image, and min-max
// normalised to [0, 1].
//
// antonioGaussian: zero-pad to an n x n square (n = the next power of two >= the larger
// side), multiply the 2-D DFT by G(fx, fy) = exp(-(fx^2 + fy^2) / s^2), s = fc / sqrt(ln 2),
// fx, fy in cycles per padded image, inverse DFT, real part, crop the top-left h x w. G is
// separable and real and even, so the same result is a circular convolution of the padded
// image with k(dy) k(dx), k = the inverse DFT of exp(-f^2 / s^2): that is what runs here,
// skipping all-zero rows, so it costs (rows with fixations) x h x w rather than two FFTs.
#include "compute/attention/fixation_selection.hpp"
#include "compute/attention/map.hpp"

namespace vistf::attention {

/// 1 at every fixated pixel (the MIT metrics' binary map; duplicates count once).
Map binary_fixation_map(const SelectedFixations& fixations);
/// Per pixel: the number of participants who fixated it.
Map participant_count_map(const SelectedFixations& fixations);
/// Per pixel: the summed fixation duration (ms) of all fixations on it.
Map duration_map(const SelectedFixations& fixations);

/// Torralba's antonioGaussian as described above; exact up to rounding.
Map mit_gaussian_blur(const Map& map, double cutoff_cycles = 8.0);

enum class FixationWeighting { participants, duration };
/// "participants" or "duration"; throws OptionError naming {weighting}.
FixationWeighting parse_fixation_weighting(const std::string& name);
const char* fixation_weighting_name(FixationWeighting weighting);
/// The normalised fixation map: weighting picks participant_count_map or duration_map.
Map fixation_map(const SelectedFixations& fixations, FixationWeighting weighting = FixationWeighting::participants, double cutoff_cycles = 8.0);

}  // namespace vistf::attention
