// The CUDA launch wrappers on a real NVIDIA GPU, against the same C++ references as their
// host twins (test_som_twins.cpp, test_replay_twin.cpp). Built only with VISTF_CUDA; without
// a CUDA device each test skips, saying why, so none counts as passed.
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "compute/cluster/som.hpp"
#include "compute/cluster/som_online.hpp"
#include "compute/visibility/host_replay.hpp"
#include "compute/visibility/replay_cuda.hpp"
#include "compute/visibility/visibility.hpp"
#include "engine/gpu/backend.hpp"
#include "engine/gpu/cuda_device.hpp"
#include "tests/support/gpu_env.hpp"
#include "tests/support/phantoms.hpp"

using namespace vistf;

namespace {

class CudaKernels : public ::testing::Test {
protected:
    void SetUp() override {
        if (const std::string why = cuda_unavailable_reason(); !why.empty()) GTEST_SKIP() << "not run: " << why;
    }
};

// Vulkan records the runs, CUDA replays them: both a Vulkan device and a CUDA one.
class CudaWithVulkan : public test::GpuTest {
protected:
    void SetUp() override {
        if (const std::string why = cuda_unavailable_reason(); !why.empty()) GTEST_SKIP() << "not run: " << why;
        test::GpuTest::SetUp();
    }
};

std::vector<float> normal_samples(std::size_t count, int dims, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> g(0, 1);
    std::vector<float> s(count * dims);
    for (auto& v : s) v = g(rng);
    return s;
}

}  // namespace

TEST_F(CudaKernels, BmuSearchEqualsTheReference) {
    const std::size_t count = 20000;
    const auto samples = normal_samples(count, 7, 1);
    SomParams p;
    p.size = 64;
    const Som som = initial_som(samples, count, 7, p);
    const BmuResult gpu = som_bmu_cuda(som, samples, count), ref = som_bmu_reference(som, samples, count);
    EXPECT_EQ(gpu.first, ref.first);
    EXPECT_EQ(gpu.second, ref.second);
    EXPECT_EQ(gpu.distance2, ref.distance2);
}

TEST_F(CudaKernels, OnlineStepsEqualTheReferenceBitForBit) {
    const std::size_t count = 4000;
    const auto samples = normal_samples(count, 7, 2);
    SomParams p;
    p.size = 96;
    Som ref = initial_som(samples, count, 7, p), gpu = ref;
    OnlineSteps steps;
    std::mt19937 rng(3);
    for (std::size_t j = 0; j < count; ++j) {
        steps.sample.push_back(static_cast<std::uint32_t>(rng() % count));
        steps.eta.push_back(0.1f * std::exp(-static_cast<float>(j) / count));
        steps.sigma.push_back(40.0f * std::exp(-3.0f * static_cast<float>(j) / count));
    }
    std::vector<std::uint32_t> ref_bmus, gpu_bmus;
    som_online_reference(ref, samples, steps, &ref_bmus);
    som_online_cuda(gpu, samples, count, steps, &gpu_bmus);
    EXPECT_EQ(gpu_bmus, ref_bmus);
    EXPECT_EQ(0, std::memcmp(gpu.weights.data(), ref.weights.data(), ref.weights.size() * 4)) << "weights differ in their bits";
}

TEST_F(CudaKernels, ReplayEqualsTheHostReplay) {
    // Rays of 1..40 runs, one block each or linked, as visibility_runs.comp lays them out.
    std::mt19937 rng(4);
    const std::uint32_t views = 2, per_view = 5000, bins = 257;
    std::vector<float> opacity(bins);
    for (auto& a : opacity) a = std::uniform_real_distribution<float>(0, 0.03f)(rng);
    std::vector<std::uint32_t> heads, blocks;
    for (std::uint32_t r = 0; r < views * per_view; ++r) {
        const std::size_t runs = 1 + rng() % 40;
        heads.push_back(static_cast<std::uint32_t>(blocks.size() / 16));
        for (std::size_t k = 0; k < runs; ++k) {
            if (k % 15 == 0 && k) blocks[blocks.size() - 1] = static_cast<std::uint32_t>(blocks.size() / 16);  // link the next block
            if (k % 15 == 0) blocks.resize(blocks.size() + 16, 0);
            blocks[blocks.size() - 16 + k % 15] = static_cast<std::uint32_t>(rng() % bins) << 16 | (1 + rng() % 200);
        }
        if (runs % 15 == 0) blocks.back() = 0xffffffffu;  // a full last block: no next one
    }
    std::vector<RenderParams> params(views);
    const std::vector<float> termination = {1.0f, 0.9f};
    for (std::uint32_t v = 0; v < views; ++v) params[v].termination_opacity = termination[v];
    cuda::CudaReplay replay(heads, blocks, termination, per_view);
    for (int table = 0; table < 2; ++table) {  // resident runs, a fresh table each time
        std::vector<std::uint64_t> gpu(bins, 0);
        replay.add(opacity, gpu.data());
        EXPECT_EQ(gpu, replay_runs_on_host({flatten_runs(0, views, heads, blocks)}, params, per_view, opacity)) << "table " << table;
        for (auto& a : opacity) a *= 0.5f;
    }
}

TEST_F(CudaWithVulkan, GpuVisibilityReplayedByCudaEqualsMarchingBitForBit) {
    const VolumeRenderData vol = prepare_volume(test::shells_phantom());
    VisibilityParams vp;
    vp.image = 40;
    vp.early_termination = 0.9;
    vp.replay = false;
    GpuVisibility march(ctx(), vol, vp);
    vp.replay = true;
    vp.backend = Backend::cuda;
    vp.run_buffer_bytes = 300 * 1024;  // several chunks of views
    GpuVisibility replay(ctx(), vol, vp);
    for (std::uint32_t seed : {2u, 8u, 11u}) {  // the first records (Vulkan), the others replay (CUDA)
        const auto alpha = corrected_opacity(test::random_opacity(256 * 16, seed), vp.step);
        const VisibilityBins a = march.compute(alpha), b = replay.compute(alpha);
        EXPECT_EQ(a.e, b.e) << "seed " << seed;
        EXPECT_EQ(a.vis, b.vis) << "seed " << seed;
    }
    EXPECT_TRUE(replay.replays_on_cuda());
    EXPECT_GT(replay.run_chunks(), 1u);
}

TEST_F(CudaWithVulkan, TheVulkanGpuIsTheCudaDeviceOfTheSameUuid) {
    const int device = gpu::use_cuda_device_of(ctx());
    if (ctx().device_name().find("NVIDIA") != std::string::npos) {
        EXPECT_GE(device, 0) << ctx().device_name() << ": no CUDA device has its UUID";
    } else {
        EXPECT_EQ(device, -1) << ctx().device_name() << " is no CUDA device";
    }
}
