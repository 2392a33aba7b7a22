// shaders/igm_histogram.comp against its C++ reference (igm_histogram_reference): the counts
// per (intensity, gradient-magnitude) bin must match exactly, on phantoms and real volumes.
#include <cmath>
#include <cstring>

#include "compute/histogram/igm_histogram.hpp"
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

}  // namespace

TEST_F(GpuTest, IgmHistogramMatchesReferenceExactly) {
    std::vector<Volume> volumes{phantom_sphere(37, ScalarType::u8), phantom_sphere(29, ScalarType::i16)};
    for (const char* file : {"ct/engine.nii.gz", "ct/headsq/quarter.nhdr"}) {
        const auto path = test::shared_data(file);
        if (std::filesystem::exists(path)) volumes.push_back(io::read_volume(path));
    }
    for (const Volume& v : volumes) {
        const VolumeRenderData vol = prepare_volume(v);
        const DeviceVolume device_volume(ctx(), vol);  // one upload for every bin layout
        for (auto [ni, ng] : {std::pair{256, 16}, std::pair{256, 256}, std::pair{64, 1}}) {
            const IgmHistogram gpu = igm_histogram_gpu(device_volume, ni, ng), cpu = igm_histogram_reference(vol, ni, ng);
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
