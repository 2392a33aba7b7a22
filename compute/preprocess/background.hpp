#pragma once
// The voxels as values and without their background, which the two-level clustering and the
// rule-enhanced TF both start from (here, not under either method).
// Background removal (Wang, Chapter 4): region growing from the
// volume's six border faces, 6-connected, through voxels below a threshold. Air around a CT
// and the dark field around an MR are reached; dark structures enclosed by tissue (lungs,
// ventricles) are not, so they stay to be clustered.
// Automatic threshold: Otsu's on a 256-bin histogram of the values over the volume's range.
// Voxels without data (NaN, infinite) are always background and seed the growth.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/util/progress.hpp"
#include "engine/volume/volume.hpp"

namespace vistf {

struct BackgroundParams {
    std::optional<double> threshold;  ///< voxels below it may be background; nullopt: Otsu
    bool enabled = true;              ///< false: no voxel is background
};
/// Throws InvalidParameter ("background-threshold") for a non-finite threshold and OptionError
/// for a threshold given with removal turned off: what each front end checks its options by.
void validate(const BackgroundParams& params);

struct Background {
    std::vector<std::uint8_t> mask;  ///< per voxel: 1 = background
    double threshold = 0;            ///< as used
    std::string rule;                ///< "otsu", "given" or "none"
    std::size_t background_voxels = 0, foreground_voxels = 0;
};

/// Otsu's threshold of `values` over [lo, hi] with `bins` bins: the bin edge that maximises
/// the between-class variance (the upper edge of the lower class).
double otsu_threshold(const std::vector<float>& values, double lo, double hi, int bins = 256);

/// The voxel values as floats (the features and the region growing read these), voxels
/// without data filled as on the device (no_data.hpp: filled_values).
std::vector<float> voxel_values(const Volume& v);

/// Throws as validate does (with removal on), and OptionInputError (naming
/// {background-threshold}) when no voxel would be left (everything background).
Background remove_background(const Volume& v, const std::vector<float>& values, const BackgroundParams& params);

}  // namespace vistf
