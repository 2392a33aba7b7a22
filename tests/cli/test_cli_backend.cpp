// --backend vulkan|cuda|auto and VISTF_BACKEND: cuda without an NVIDIA GPU (or in a build
// without CUDA) exits 4 saying why, a bad name exits 2, and the report says what ran.
#include <fstream>

#include <gtest/gtest.h>

#include "engine/gpu/backend.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/run_cli.hpp"

using namespace vistf;
using test::q;
using test::run_vistf;

namespace {

// Two nested regions, 20^3 f32 raw: enough for a 4 x 4 SOM and two clusters.
void write_backend_phantom(const std::filesystem::path& path) {
    std::ofstream f(path, std::ios::binary);
    for (int z = 0; z < 20; ++z)
        for (int y = 0; y < 20; ++y)
            for (int x = 0; x < 20; ++x) {
                const double r = std::hypot(x - 9.5, y - 9.5, z - 9.5);
                const float v = r < 4 ? 600.0f + static_cast<float>(x % 3) : r < 8 ? 300.0f + static_cast<float>(y % 5) : 0.0f;
                f.write(reinterpret_cast<const char*>(&v), 4);
            }
}

}  // namespace

TEST(CliBackend, CudaWithoutAnNvidiaGpuExits4SayingWhy) {
    if (cuda_unavailable_reason().empty()) GTEST_SKIP() << "not run: a CUDA device is here, so --backend cuda runs";
    const auto dir = test::scratch_dir();
    write_backend_phantom(dir / "p.raw");
    const std::string cluster = "cluster " + q(dir / "p.raw") + " --dims 20x20x20 --type f32 --som 4 --clusters 2 --features int,mean --sample 1 -o " + q(dir / "s.json");
    for (const std::string& args : {"--backend cuda " + cluster, cluster + " --backend cuda"}) {
        const auto r = run_vistf(args);
        EXPECT_EQ(r.code, 4) << args << ": " << r.err;
        EXPECT_NE(r.err.find("vistf: error: backend cuda: "), std::string::npos) << r.err;
        EXPECT_TRUE(r.err.find("no NVIDIA GPU") != std::string::npos || r.err.find("built without CUDA") != std::string::npos) << r.err;
    }
    const auto env = run_vistf(cluster, "VISTF_BACKEND=cuda");
    EXPECT_EQ(env.code, 4) << env.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "s.json"));
    EXPECT_EQ(run_vistf(cluster + " --backend vulkan", "VISTF_BACKEND=cuda").code, 0) << "the option wins over the environment";
    // Commands that run no kernel with a CUDA twin do not look for CUDA.
    EXPECT_EQ(run_vistf("devices", "VISTF_BACKEND=cuda").code, 0);
    EXPECT_EQ(run_vistf("render --help", "VISTF_BACKEND=cuda").code, 0);
}

TEST(CliBackend, AnUnknownBackendIsAUsageError) {
    const auto r = run_vistf("--backend bogus devices");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("--backend must be in vulkan, cuda, auto, got \"bogus\""), std::string::npos) << r.err;
    const auto env = run_vistf("devices", "VISTF_BACKEND=opencl");
    EXPECT_EQ(env.code, 2);
    EXPECT_NE(env.err.find("VISTF_BACKEND must be vulkan, cuda or auto, got \"opencl\""), std::string::npos) << env.err;
}

TEST(CliBackend, VulkanAndAutoRunAndTheReportSaysVulkan) {
    const auto dir = test::scratch_dir();
    write_backend_phantom(dir / "p.raw");
    const std::string common = " --dims 20x20x20 --type f32 --som 4 --clusters 2 --features int,mean --sample 1 -o " + q(dir / "s.json");
    const auto vulkan = run_vistf("cluster " + q(dir / "p.raw") + common + " --backend vulkan --report " + q(dir / "v.json"));
    ASSERT_EQ(vulkan.code, 0) << vulkan.err;
    EXPECT_EQ(test::read_json(dir / "v.json")["backend"], "vulkan");
    const auto automatic = run_vistf("--backend auto cluster " + q(dir / "p.raw") + common + " --report " + q(dir / "a.json"));
    ASSERT_EQ(automatic.code, 0) << automatic.err;
    EXPECT_EQ(test::read_json(dir / "a.json")["backend"], "vulkan") << "auto takes Vulkan";
}
