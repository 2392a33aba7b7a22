// The two-level clustering's shaders against their C++ references: voxel features
// (shaders/voxel_features.comp), SOM best-matching units (shaders/som_bmu.comp, pruned
// search against the full scan) and the weighted assignment (shaders/cluster_assign.comp).
#include <cmath>
#include <random>

#include "compute/cluster/background.hpp"
#include "compute/cluster/cluster_assign.hpp"
#include "compute/cluster/som.hpp"
#include "compute/cluster/voxel_features.hpp"
#include "engine/io/volume_reader.hpp"
#include "tests/support/gpu_env.hpp"
#include "tests/support/paths.hpp"

using namespace vistf;
using vistf::test::GpuTest;

namespace {

// A noisy ball on anisotropic voxels, sides no multiple of a workgroup.
Volume noisy_ball(std::array<std::size_t, 3> dims, std::uint32_t seed) {
    Volume v;
    v.dims = dims;
    v.spacing = {0.8, 1.0, 1.7};
    v.type = ScalarType::f32;
    v.data.resize(v.voxel_count() * 4);
    std::mt19937 rng(seed);
    std::normal_distribution<float> noise(0, 40);
    for (std::size_t z = 0; z < dims[2]; ++z)
        for (std::size_t y = 0; y < dims[1]; ++y)
            for (std::size_t x = 0; x < dims[0]; ++x) {
                const double r = std::hypot(x - dims[0] / 2.0, y - dims[1] / 2.0, z - dims[2] / 2.0);
                const float value = (r < dims[0] / 3.0 ? 900.0f : -200.0f) + static_cast<float>(40 * std::sin(0.3 * x)) + noise(rng);
                std::memcpy(v.data.data() + 4 * v.index(x, y, z), &value, 4);
            }
    return v;
}

FeatureInput all_voxels(const Volume& v, const std::vector<float>& values) {
    std::vector<std::uint32_t> voxels(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) voxels[i] = static_cast<std::uint32_t>(i);
    return feature_input(v, values, std::move(voxels));
}

// Largest difference per column relative to the column's largest magnitude.
double worst_relative_difference(const FeatureTable& a, const FeatureTable& b, int& column) {
    double worst = 0;
    for (int c = 0; c < a.columns; ++c) {
        double scale = 1e-30, diff = 0;
        for (std::size_t r = 0; r < a.rows; ++r) {
            scale = std::max(scale, std::fabs(static_cast<double>(b.row(r)[c])));
            diff = std::max(diff, std::fabs(static_cast<double>(a.row(r)[c]) - b.row(r)[c]));
        }
        if (diff / scale > worst) {
            worst = diff / scale;
            column = c;
        }
    }
    return worst;
}

}  // namespace

TEST_F(GpuTest, VoxelFeaturesMatchReference) {
    const Volume v = noisy_ball({23, 19, 17}, 3);
    const std::vector<float> values = voxel_values(v);
    for (int n : {3, 5, 7}) {
        FeatureParams p;
        p.neighbourhood = n;
        const FeatureInput in = all_voxels(v, values);
        const FeatureTable gpu = voxel_features_gpu(ctx(), in, p), cpu = voxel_features_reference(in, p);
        ASSERT_EQ(gpu.rows, cpu.rows);
        int column = -1;
        EXPECT_LT(worst_relative_difference(gpu, cpu, column), 1e-4) << "neighbourhood " << n << ", feature " << column;
    }
}

TEST_F(GpuTest, VoxelFeaturesFollowTheRequestedOrderAndSubset) {
    const Volume v = noisy_ball({15, 14, 13}, 4);
    const std::vector<float> values = voxel_values(v);
    FeatureInput in = all_voxels(v, values);
    in.voxels.erase(std::remove_if(in.voxels.begin(), in.voxels.end(), [](std::uint32_t i) { return i % 3 == 1; }), in.voxels.end());
    FeatureParams all, some;
    some.features = {VoxelFeature::kurtosis, VoxelFeature::intensity, VoxelFeature::entropy};
    const FeatureTable full = voxel_features_reference(in, all), part = voxel_features_gpu(ctx(), in, some);
    ASSERT_EQ(part.columns, 3);
    for (std::size_t r = 0; r < part.rows; ++r) {
        EXPECT_NEAR(part.row(r)[0], full.row(r)[7], 1e-4 * std::max(1.0f, std::fabs(full.row(r)[7])));
        EXPECT_EQ(part.row(r)[1], full.row(r)[0]);
        EXPECT_NEAR(part.row(r)[2], full.row(r)[5], 1e-4);
    }
}

TEST_F(GpuTest, VoxelFeaturesMatchReferenceOnRealVolumeSlabs) {
    const auto path = test::shared_data("ct/tooth.nrrd");
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "skipped: " << path << " absent (see ../shared/data/README.md)";
    const Volume v = io::read_volume(path);
    const std::vector<float> values = voxel_values(v);
    const Background bg = remove_background(v, values, {});
    FeatureInput in = all_voxels(v, values);
    in.voxels.clear();
    for (std::size_t i = 0; i < values.size(); ++i)
        if (!bg.mask[i] && i % 7 == 0) in.voxels.push_back(static_cast<std::uint32_t>(i));
    FeatureParams p;
    const FeatureTable cpu = voxel_features_reference(in, p);
    int column = -1;
    EXPECT_LT(worst_relative_difference(voxel_features_gpu(ctx(), in, p), cpu, column), 1e-4) << "feature " << column;
    // Again with allocations capped so that the volume goes through in slabs of a few slices.
    gpu::ContextOptions o = gpu::with_environment({});
    o.validation = true;
    o.max_allocation_bytes = 4 * 103 * 94 * 40;  // two slices of outputs per slab
    const gpu::Context small(o);
    const FeatureTable slabs = voxel_features_gpu(small, in, p);
    EXPECT_LT(worst_relative_difference(slabs, cpu, column), 1e-4) << "slabs, feature " << column;
    EXPECT_TRUE(small.validation_messages().empty());
}

TEST_F(GpuTest, SomBestMatchingUnitsMatchTheFullScan) {
    for (const auto& [m, dims] : {std::pair{16, 3}, std::pair{21, 7}, std::pair{40, 8}}) {
        std::mt19937 rng(static_cast<std::uint32_t>(m));
        std::normal_distribution<float> g(0, 1);
        const std::size_t count = 3001;
        std::vector<float> samples(count * dims);
        for (auto& s : samples) s = g(rng);
        SomParams p;
        p.size = m;
        Som som = initial_som(samples, count, dims, p);
        for (std::size_t i = 0; i < samples.size(); i += 97) samples[i] = som.weights[i % som.weights.size()];  // exact ties with neurons
        // A smooth, partly trained map: some patches far, some near every sample.
        for (std::size_t i = 0; i < som.weights.size(); ++i) som.weights[i] += 0.3f * std::sin(static_cast<float>(i));
        GpuBmuSearch search(ctx(), m * m, dims, count);
        search.set_samples(samples, count);
        for (int pass = 0; pass < 2; ++pass) {  // the second pass runs with the samples reordered by BMU
            const BmuResult gpu = search.run(som), cpu = som_bmu_reference(som, samples, count);
            std::size_t first = 0, second = 0, distance = 0;
            for (std::size_t s = 0; s < count; ++s) {
                first += gpu.first[s] != cpu.first[s];
                second += gpu.second[s] != cpu.second[s];
                distance += gpu.distance2[s] != cpu.distance2[s];
            }
            EXPECT_EQ(first, 0u) << m << "x" << m << " map, " << dims << " features, pass " << pass;
            EXPECT_EQ(second, 0u) << m << "x" << m << " map, " << dims << " features, pass " << pass;
            if (test::is_exact_driver(ctx())) {
                EXPECT_EQ(distance, 0u);
            }
        }
    }
}

TEST_F(GpuTest, ClusterAssignmentMatchesReference) {
    std::mt19937 rng(5);
    std::normal_distribution<float> g(0, 1);
    FeatureTable t;
    t.rows = 10007;
    t.columns = 5;
    for (std::size_t i = 0; i < t.rows * 5; ++i) t.values.push_back(g(rng));
    ClusterCentres c;
    c.k = 37;
    c.dims = 5;
    for (int i = 0; i < c.k * 5; ++i) c.values.push_back(g(rng));
    for (int i = 0; i < c.k; ++i) c.weights.push_back(0.5f + 0.05f * static_cast<float>(i % 20));
    std::copy_n(c.values.begin(), 5, t.values.begin());  // a row on a centre
    EXPECT_EQ(assign_gpu(ctx(), t, c), assign_reference(t, c));
}
