// shaders/volume_histogram.comp against its C++ reference: counts must match exactly.
#include <cmath>
#include <cstring>

#include "compute/histogram/igm_histogram.hpp"
#include "compute/histogram/volume_histogram.hpp"
#include "engine/io/volume_reader.hpp"
#include "tests/support/gpu_env.hpp"
#include "tests/support/paths.hpp"

using namespace vistf;
using vistf::test::GpuTest;

namespace {

Volume phantom_sphere(std::size_t n, ScalarType type) {
    Volume v;
    v.dims = {n, n + 3, n + 5};  // not multiples of the workgroup size
    v.type = type;
    v.data.resize(v.voxel_count() * scalar_size(type));
    const double c = static_cast<double>(n) / 2;
    for (std::size_t z = 0; z < v.dims[2]; ++z)
        for (std::size_t y = 0; y < v.dims[1]; ++y)
            for (std::size_t x = 0; x < v.dims[0]; ++x) {
                const double r = std::sqrt((x - c) * (x - c) + (y - c) * (y - c) + (z - c) * (z - c));
                const double value = type == ScalarType::u8 ? std::max(0.0, 255 - 6 * r) : std::max(-1000.0, 3000 - 120 * r);
                const std::size_t i = v.index(x, y, z);
                if (type == ScalarType::u8) v.data[i] = static_cast<std::byte>(value);
                else {
                    const auto s = static_cast<std::int16_t>(value);
                    std::memcpy(v.data.data() + 2 * i, &s, 2);
                }
            }
    return v;
}

void expect_gpu_matches_reference(const gpu::Context& ctx, const Volume& v, std::uint32_t bins) {
    const gpu::VolumeTexture tex = gpu::upload_volume(ctx, v);
    const auto levels = encode_texels(v, tex.encoding);
    const auto ref = volume_histogram_reference(levels, tex.encoding, {.bins = bins});
    const auto got = volume_histogram_gpu(ctx, tex, {.bins = bins});
    ASSERT_EQ(got.size(), ref.size());
    std::size_t bad = 0, first = 0;
    for (std::size_t b = 0; b < ref.size(); ++b)
        if (got[b] != ref[b] && bad++ == 0) first = b;
    EXPECT_EQ(bad, 0u) << bad << " of " << bins << " bins differ; first at bin " << first << ": gpu " << got[first] << ", cpu " << ref[first];
    std::uint64_t total = 0;
    for (auto c : got) total += c;
    EXPECT_EQ(total, v.voxel_count());
}

}  // namespace

TEST_F(GpuTest, HistogramOfU8PhantomMatchesReference) { expect_gpu_matches_reference(ctx(), phantom_sphere(37, ScalarType::u8), 256); }

TEST_F(GpuTest, HistogramOfI16PhantomMatchesReferenceForSeveralBinCounts) {
    const Volume v = phantom_sphere(29, ScalarType::i16);
    for (std::uint32_t bins : {1u, 16u, 256u, 4096u}) expect_gpu_matches_reference(ctx(), v, bins);
}

TEST_F(GpuTest, HistogramOfRealVolumesMatchesReference) {
    for (const char* file : {"ct/engine.nii.gz", "ct/headsq/quarter.nhdr", "sim/hydrogen.vti"}) {
        const auto path = test::shared_data(file);
        VISTF_REQUIRE_SHARED(path);
        SCOPED_TRACE(file);
        expect_gpu_matches_reference(ctx(), io::read_volume(path), 256);
    }
}

TEST_F(GpuTest, IgmHistogramMatchesReferenceExactly) {
    std::vector<Volume> volumes{phantom_sphere(37, ScalarType::u8), phantom_sphere(29, ScalarType::i16)};
    for (const char* file : {"ct/engine.nii.gz", "ct/headsq/quarter.nhdr"}) {
        const auto path = test::shared_data(file);
        if (std::filesystem::exists(path)) volumes.push_back(io::read_volume(path));
    }
    for (const Volume& v : volumes) {
        const VolumeRenderData vol = prepare_volume(v);
        for (auto [ni, ng] : {std::pair{256, 16}, std::pair{256, 256}}) {
            const IgmHistogram gpu = igm_histogram_gpu(ctx(), vol, ni, ng), cpu = igm_histogram_reference(vol, ni, ng);
            std::size_t bad = 0;
            double total = 0;
            for (std::size_t b = 0; b < cpu.counts.size(); ++b) {
                bad += gpu.counts[b] != cpu.counts[b];
                total += gpu.counts[b];
            }
            EXPECT_EQ(bad, 0u) << v.source << " " << ni << "x" << ng << ": bins differ";
            EXPECT_EQ(total, static_cast<double>(v.voxel_count()));
        }
    }
}
