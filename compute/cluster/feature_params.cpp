// The feature list's names and the parameters' ranges: host code, shared by the GPU features
// and the session parser (which the fuzz target builds without Vulkan).
#include <algorithm>
#include <string>

#include "compute/cluster/voxel_features.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"

namespace vistf {

namespace {
const char* const kNames[kVoxelFeatureCount] = {"int", "gmag", "d2", "mean", "std", "entropy", "skew", "kurt"};
}  // namespace

const char* feature_name(VoxelFeature f) { return kNames[static_cast<int>(f)]; }

std::vector<VoxelFeature> parse_features(const std::string& list) {
    std::vector<VoxelFeature> out;
    for (const auto& part : text::split(list, ",")) {
        const std::string name(part);
        const auto it = std::find(std::begin(kNames), std::end(kNames), name);
        if (it == std::end(kNames)) throw InvalidParameter("features", "\"" + name + "\"", "int,gmag,d2,mean,std,entropy,skew,kurt");
        const auto f = static_cast<VoxelFeature>(it - std::begin(kNames));
        if (std::find(out.begin(), out.end(), f) != out.end()) throw InvalidParameter("features", "\"" + list + "\"", "names given once each");
        out.push_back(f);
    }
    if (out.empty()) throw InvalidParameter("features", "\"\"", "one or more of int,gmag,d2,mean,std,entropy,skew,kurt");
    return out;
}

void validate(const FeatureParams& p) {
    if (p.features.empty() || p.features.size() > kVoxelFeatureCount) throw InvalidParameter("features", p.features.size(), "1..8 features");
    if (p.neighbourhood < 3 || p.neighbourhood > 15 || p.neighbourhood % 2 == 0) throw InvalidParameter("neighbourhood", p.neighbourhood, "odd numbers 3..15");
    if (p.entropy_bins < 2 || p.entropy_bins > 64) throw InvalidParameter("entropy-bins", p.entropy_bins, "2..64");
}

FeatureInput feature_input(const Volume& v, const std::vector<float>& values, std::vector<std::uint32_t> voxels) {
    FeatureInput in;
    in.dims = v.dims;
    in.spacing = v.spacing;
    in.values = &values;
    if (!values.empty()) {
        const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
        in.value_min = *lo;
        in.value_max = *hi;
    }
    in.voxels = std::move(voxels);
    return in;
}

}  // namespace vistf
