#pragma once
// Summary statistics for `vistf info`: range, mean, standard deviation, percentiles and a
// coarse histogram. Percentiles come from a 4096-bin histogram over the value range, so
// they are exact to 1/4096 of the range (exact for u8 data). Only finite voxels count
// (no_data.hpp).
#include <array>
#include <cstdint>
#include <vector>

#include "engine/volume/volume.hpp"

namespace vistf {

struct VolumeStats {
    ValueRange range;
    double mean = 0;
    double stddev = 0;
    std::array<double, 5> percentiles{};  ///< at percentile_levels
    std::size_t at_minimum = 0;           ///< voxels equal to the minimum (background, often)
    std::vector<std::uint64_t> histogram; ///< `bins` equal-width bins over range
};

inline constexpr std::array<double, 5> percentile_levels{1, 5, 50, 95, 99};

VolumeStats compute_stats(const Volume& v, std::size_t bins = 32);

/// Otsu's split of a histogram: the bin index b that maximises the between-class variance
/// of bins [0, b] against (b, end). 0 for fewer than two occupied bins.
std::size_t otsu_split(const std::vector<double>& counts);

/// The foreground of a scan: the finite voxels above Otsu's threshold over 256 bins of the
/// value range (air around a CT, the dark field of an MR fall below it).
struct Foreground {
    double threshold = 0;
    std::size_t voxels = 0;
    /// The values at `levels` (percent, ascending) of the foreground voxels, exact to
    /// 1/4096 of the range.
    std::vector<double> percentiles;
};
Foreground foreground_percentiles(const Volume& v, const std::vector<double>& levels);
/// The same with the volume's value range already known (one pass over the voxels, not two).
Foreground foreground_percentiles(const Volume& v, const std::vector<double>& levels, const ValueRange& range);

}  // namespace vistf
