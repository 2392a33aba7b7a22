#pragma once
// Saliency-benchmark metrics with the MIT Saliency Benchmark's definitions (cvzoya/saliency,
// code_forMetrics; ../shared/attention/METRICS.md restates them): S is the saliency map,
// B the binary fixation map (fixated pixels, each once), Fc the continuous fixation map.
// A saliency map of another size is first resampled bilinearly onto B's grid (MATLAB's
// imresize is bicubic, so give maps at the stimulus size for comparable numbers).
// Every function throws InputError when B has no fixated pixel.
#include <cstdint>

#include "compute/attention/map.hpp"

namespace vistf::attention {

/// AUC-Judd: thresholds at the saliency of each fixated pixel. `jitter` adds U(0,1)/1e7
/// per pixel first (the benchmark's default, to break ties), drawn from `seed`.
double auc_judd(const Map& saliency, const Map& fixated, bool jitter = false, std::uint64_t seed = 1);
/// AUC-Borji: negatives are `splits` sets of n pixels drawn uniformly with replacement;
/// thresholds every `step` on [0, max]. Mean over splits.
double auc_borji(const Map& saliency, const Map& fixated, int splits = 100, double step = 0.1, std::uint64_t seed = 1);
/// Shuffled AUC: negatives are the saliency at fixated pixels of other images (`other` > 0),
/// min(n, #other) of them per split, without replacement within a split.
double auc_shuffled(const Map& saliency, const Map& fixated, const Map& other, int splits = 100, double step = 0.1, std::uint64_t seed = 1);
/// Normalized scanpath saliency: mean z-score (N - 1 std) of S over fixated pixels.
double nss(const Map& saliency, const Map& fixated);
/// Pearson correlation of S and Fc.
double cc(const Map& saliency, const Map& fixation_map);
/// Similarity (histogram intersection) of the min-max normalised, unit-sum maps.
double sim(const Map& saliency, const Map& fixation_map);
/// KL(Fc || S) of the unit-sum maps, natural log, eps = 2.2204e-16 as in the benchmark.
double kl_divergence(const Map& saliency, const Map& fixation_map);
/// Information gain over a baseline map, bits per fixated pixel.
double information_gain(const Map& saliency, const Map& fixated, const Map& baseline);

/// MATLAB's eps, the benchmark's regulariser.
inline constexpr double kMatlabEps = 2.220446049250313e-16;

}  // namespace vistf::attention
