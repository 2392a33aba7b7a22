#pragma once
// Normalised voxel features of a real volume (../shared/data) for the SOM twin tests: the
// C++ reference features of every k-th voxel, z-scored, as `vistf cluster` trains on.
#include <algorithm>
#include <filesystem>
#include <optional>
#include <vector>

#include "compute/cluster/voxel_features.hpp"
#include "compute/preprocess/background.hpp"
#include "engine/io/volume_reader.hpp"

namespace vistf::test {

struct RealSample {
    std::vector<float> values;  ///< count x dims
    std::size_t count = 0;
    int dims = 0;
};

/// About `wanted` voxels of `path` with intensity, gradient magnitude, mean and standard
/// deviation (3^3 neighbourhood); nothing when the file is absent.
inline std::optional<RealSample> real_features(const std::filesystem::path& path, std::size_t wanted) {
    if (!std::filesystem::exists(path)) return std::nullopt;
    const Volume v = io::read_volume(path);
    const std::vector<float> values = voxel_values(v);
    std::vector<std::uint32_t> voxels;
    const std::size_t step = std::max<std::size_t>(1, v.voxel_count() / wanted);
    for (std::size_t i = step / 2; i < v.voxel_count(); i += step) voxels.push_back(static_cast<std::uint32_t>(i));
    FeatureParams p;
    p.features = {VoxelFeature::intensity, VoxelFeature::gradient, VoxelFeature::mean, VoxelFeature::std_dev};
    p.neighbourhood = 3;
    FeatureTable t = voxel_features_reference(feature_input(v, values, voxels), p);
    normalize(t, fit_normalization(t, "zscore"));
    return RealSample{std::move(t.values), t.rows, t.columns};
}

}  // namespace vistf::test
