#pragma once
// The voxel features of the two-level clustering (Wang, Chapter 4), per non-background voxel:
//   intensity           the value;
//   gradient magnitude  |g|, g by central differences over the physical spacing (one-sided at
//                       the border);
//   second derivative   g^T H g / |g|^2 along the gradient, H by central differences (0 where
//                       |g| = 0);
//   local mean, standard deviation, entropy, skewness, kurtosis: first-order statistics of the
//                       values in the n x n x n neighbourhood (the part inside the volume).
//                       Moments are central and population-normalised: skewness m3 / s^3,
//                       kurtosis m4 / s^4 (both 0 where s = 0); entropy in bits of the
//                       neighbourhood's histogram with `entropy_bins` bins over the volume's
//                       value range.
// GPU kernel: shaders/voxel_features.comp; voxel_features_reference is its C++ twin. The GPU
// runs in z-slabs sized to the device's storage-buffer limit.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/gpu/context.hpp"
#include "engine/util/progress.hpp"
#include "engine/volume/volume.hpp"

namespace vistf {

enum class VoxelFeature : std::uint32_t { intensity, gradient, second_derivative, mean, std_dev, entropy, skewness, kurtosis };
inline constexpr int kVoxelFeatureCount = 8;
/// The command line's names: int gmag d2 mean std entropy skew kurt.
const char* feature_name(VoxelFeature f);
/// Parses a comma-separated list of names; throws InvalidParameter ("features") for unknown
/// or repeated names.
std::vector<VoxelFeature> parse_features(const std::string& list);

struct FeatureParams {
    std::vector<VoxelFeature> features{VoxelFeature::intensity, VoxelFeature::gradient, VoxelFeature::second_derivative,
                                       VoxelFeature::mean,      VoxelFeature::std_dev,  VoxelFeature::entropy,
                                       VoxelFeature::skewness,  VoxelFeature::kurtosis};
    int neighbourhood = 5;  ///< odd, 3..15
    int entropy_bins = 32;  ///< 2..64
};
/// Throws InvalidParameter naming the option out of range.
void validate(const FeatureParams& params);

/// What the features are computed from: the values as floats, the grid, and the voxels.
struct FeatureInput {
    std::array<std::size_t, 3> dims{};
    std::array<double, 3> spacing{1, 1, 1};
    const std::vector<float>* values = nullptr;  ///< one per voxel
    float value_min = 0, value_max = 1;          ///< the entropy histogram's range
    std::vector<std::uint32_t> voxels;           ///< linear indices, ascending
};

/// The input for `voxels` of `v` (whose values as floats are `values`, kept alive by the caller):
/// its grid, and the entropy histogram over the values' range.
FeatureInput feature_input(const Volume& v, const std::vector<float>& values, std::vector<std::uint32_t> voxels);

/// Row r holds voxel voxels[r]'s features in params.features order.
struct FeatureTable {
    std::size_t rows = 0;
    int columns = 0;
    std::vector<float> values;  ///< rows x columns
    const float* row(std::size_t r) const { return values.data() + r * static_cast<std::size_t>(columns); }
};

FeatureTable voxel_features_reference(const FeatureInput& input, const FeatureParams& params);
/// Reports "features" per slab; checks cancellation between slabs.
FeatureTable voxel_features_gpu(const gpu::Context& ctx, const FeatureInput& input, const FeatureParams& params,
                                const Progress& progress = Progress::none());

/// How raw features map to the SOM's space: (f - offset) / scale per column. Kept in the
/// session so that other voxels map the same way.
struct FeatureNormalization {
    std::string kind = "zscore";  ///< "zscore" (mean, standard deviation) or "minmax" (min, max - min)
    std::vector<double> offset, scale;
};
FeatureNormalization fit_normalization(const FeatureTable& table, const std::string& kind);
void normalize(FeatureTable& table, const FeatureNormalization& n);

}  // namespace vistf
