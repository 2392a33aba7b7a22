// Rays per view for auto-tf's visibility: each budget's optimisation time, and the D_JS of
// the TF it designs measured on the full ray grid (one ray per voxel column: the volume's
// largest dimension, at most 512, the default before the budget), so that a smaller budget is
// judged by what it designs, not by its own estimate.
//   ray_budget_bench VOLUME N...        (N: rays per view side)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include "compute/autotf/auto_tf.hpp"
#include "compute/autotf/optimize.hpp"
#include "engine/gpu/context.hpp"
#include "engine/io/volume_reader.hpp"

using namespace vistf;

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: ray_budget_bench VOLUME N...\n");
        return 2;
    }
    const VolumeRenderData vol = prepare_volume(io::read_volume(argv[1]));
    gpu::Context ctx(gpu::with_environment({}));
    const DeviceVolume device(ctx, vol);
    VisibilityParams full;
    full.image = std::min<std::uint32_t>(512, std::max({vol.dims[0], vol.dims[1], vol.dims[2]}));
    GpuVisibility judge(device, full);
    std::printf("volume %s, %ux%ux%u; full grid %u rays per side\n", argv[1], vol.dims[0], vol.dims[1], vol.dims[2], judge.views()[0].image[0]);
    std::printf("| rays per side | optimisation s | own D_JS | D_JS on the full grid | runs |\n|---|---|---|---|---|\n");
    for (int i = 2; i < argc; ++i) {
        AutoTfParams p;
        p.visibility.image = static_cast<std::uint32_t>(std::stoul(argv[i]));
        const AutoTfResult r = run_auto_tf(device, p);
        const VisibilityBins seen = judge.compute(corrected_opacity(r.opacity, p.visibility.step));
        std::printf("| %s | %.2f | %.4f | %.4f | %llu |\n", argv[i], r.timings_s.optimization, r.js_divergence().back(),
                    js_divergence(seen.distribution(), r.q), static_cast<unsigned long long>(r.visibility_runs));
        std::fflush(stdout);
    }
    return 0;
}
