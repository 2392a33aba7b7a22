// The two-level clustering's shaders against their C++ references: voxel features
// (shaders/voxel_features.comp), SOM best-matching units (shaders/som_bmu.comp, pruned
// search against the full scan) and the weighted assignment (shaders/cluster_assign.comp).
#include <cmath>
#include <random>

#include "compute/preprocess/background.hpp"
#include "compute/cluster/cluster_assign.hpp"
#include "compute/cluster/som.hpp"
#include "compute/cluster/som_online.hpp"
#include "compute/cluster/voxel_features.hpp"
#include "engine/io/volume_reader.hpp"
#include "tests/support/gpu_env.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/phantoms.hpp"

using namespace vistf;
using vistf::test::GpuTest;

namespace {

// A noisy ball on anisotropic voxels, sides no multiple of a workgroup.
Volume noisy_ball(std::array<std::size_t, 3> dims, std::uint32_t seed) {
    return test::noisy_f32_phantom(dims, seed, 40, [dims](double x, double, double, double r) {
        return (r < dims[0] / 3.0 ? 900.0f : -200.0f) + static_cast<float>(40 * std::sin(0.3 * x));
    });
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

TEST_F(GpuTest, OnlineSomMatchesReference) {
    // A 20 x 20 map of 5 features, 300 samples, 900 steps as the schedule runs them (sigma from
    // 28 down to 1), in dispatches of 128 steps and submissions of one "epoch" of 300.
    std::mt19937 rng(11);
    std::normal_distribution<float> noise(0, 1);
    const int dims = 5;
    std::vector<float> samples(300 * dims);
    for (auto& v : samples) v = noise(rng);
    Som som{20, dims, std::vector<float>(400 * dims)};
    for (auto& v : som.weights) v = 0.1f * noise(rng);
    OnlineSteps steps;
    for (int s = 0; s < 900; ++s) {
        steps.sample.push_back(static_cast<std::uint32_t>(rng() % 300));
        const double t = s / 300.0;
        steps.eta.push_back(static_cast<float>(0.1 * std::exp(-t / 3)));
        steps.sigma.push_back(static_cast<float>(28.28 * std::exp(-t * std::log(28.28) / 3)));
    }
    Som cpu = som;
    std::vector<std::uint32_t> cpu_bmus, gpu_bmus;
    som_online_reference(cpu, samples, steps, &cpu_bmus);
    GpuOnlineSom gpu(ctx(), som, samples, 300);
    gpu.run(steps, &gpu_bmus, 128);
    Som back;
    gpu.download(back);
    ASSERT_EQ(gpu_bmus.size(), cpu_bmus.size());
    std::size_t same = 0;
    for (std::size_t s = 0; s < cpu_bmus.size(); ++s) same += cpu_bmus[s] == gpu_bmus[s];
    double worst = 0;
    for (std::size_t i = 0; i < cpu.weights.size(); ++i) worst = std::max(worst, std::fabs(static_cast<double>(cpu.weights[i]) - back.weights[i]));
    if (exact_driver()) {
        EXPECT_EQ(same, cpu_bmus.size()) << "every step's BMU";
        EXPECT_EQ(worst, 0.0) << "weights bit for bit";
    } else {
        EXPECT_GE(same, cpu_bmus.size() * 99 / 100);
        EXPECT_LT(worst, 1e-3);
    }
    // The kernel's exp: within 1e-6 relative of std::exp over the range the kernel uses.
    for (float v = 0; v > -14; v -= 0.37f) EXPECT_NEAR(kernel_exp(v), std::exp(v), 1e-6 * std::exp(v)) << v;
}

TEST_F(GpuTest, OnlineTrainingOnTheDeviceEqualsTheHost) {
    std::mt19937 rng(5);
    std::normal_distribution<float> noise(0, 1);
    std::vector<float> samples(500 * 7);
    for (auto& v : samples) v = noise(rng);
    SomParams p;
    p.size = 12;
    p.epochs = 3;
    p.mode = SomParams::Mode::online;
    p.online_device = SomParams::OnlineDevice::device;
    const SomTraining host = train_som(nullptr, samples, 500, 7, p);
    const SomTraining device = train_som(&ctx(), samples, 500, 7, p);
    EXPECT_FALSE(host.online_on_device);
    EXPECT_TRUE(device.online_on_device);
    if (exact_driver()) {
        EXPECT_EQ(device.som.weights, host.som.weights);
        EXPECT_EQ(device.hits, host.hits);
    } else {
        EXPECT_NEAR(device.quantization_error, host.quantization_error, 1e-3 * host.quantization_error);
    }
    p.online_device = SomParams::OnlineDevice::automatic;
    EXPECT_EQ(train_som(&ctx(), samples, 500, 7, p).online_on_device, !ctx().is_cpu_device()) << "a CPU device trains online on the host";
}

TEST_F(GpuTest, OnlineSomMatchesReferenceOnALargerMap) {
    // 100 x 100 neurons, 1000 steps at the default steps per dispatch: the size at which long
    // dispatches went wrong on lavapipe (som_online.hpp).
    std::mt19937 rng(11);
    std::normal_distribution<float> noise(0, 1);
    const int dims = 7, m = 100, count = 1000;
    std::vector<float> samples(count * dims);
    for (auto& v : samples) v = noise(rng);
    Som som{m, dims, std::vector<float>(m * m * dims)};
    for (auto& v : som.weights) v = 0.1f * noise(rng);
    OnlineSteps steps;
    for (int s = 0; s < count; ++s) {
        steps.sample.push_back(static_cast<std::uint32_t>(rng() % count));
        const double t = 2.0 * s / count;
        steps.eta.push_back(static_cast<float>(0.1 * std::exp(-t / 2)));
        steps.sigma.push_back(static_cast<float>(141.4 * std::exp(-t * std::log(141.4) / 2)));
    }
    Som cpu = som;
    std::vector<std::uint32_t> cpu_bmus, gpu_bmus;
    som_online_reference(cpu, samples, steps, &cpu_bmus);
    GpuOnlineSom gpu(ctx(), som, samples, count);
    gpu.run(steps, &gpu_bmus);
    std::size_t same = 0;
    for (std::size_t s = 0; s < cpu_bmus.size(); ++s) same += cpu_bmus[s] == gpu_bmus[s];
    if (exact_driver()) EXPECT_EQ(same, cpu_bmus.size());
    else EXPECT_GE(same, cpu_bmus.size() * 99 / 100);
}
