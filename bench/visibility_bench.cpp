// One visibility-driven Newton step on a volume (default: the Engine CT), as in auto-tf:
// 6 axis views, 256 x 16 bins, step 0.5 voxel, 10 iterations. Prints JSON with the set-up
// (volume upload), the first evaluation (which records every ray's bin runs while it
// composites), the median later step (visibility replayed on the GPU + the host's Newton
// update) and the whole optimisation; writes the inputs of the NumPy peer
// (bench/visibility_numpy.py) into OUT_DIR: levels, gradient magnitudes, the corrected
// opacity table of the first step, the target q and the GPU's first distribution.
//   visibility_bench VOLUME OUT_DIR
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>

#include <nlohmann/json.hpp>

#include "compute/autotf/optimize.hpp"
#include "compute/autotf/target.hpp"
#include "compute/histogram/igm_histogram.hpp"
#include "compute/visibility/visibility.hpp"
#include "engine/gpu/context.hpp"
#include "engine/io/volume_reader.hpp"

using namespace vistf;
using Clock = std::chrono::steady_clock;

namespace {

template <class T>
void write_raw(const std::string& path, const std::vector<T>& v) {
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}

double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

}  // namespace

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: visibility_bench VOLUME OUT_DIR\n");
        return 2;
    }
    const std::string out = argv[2];
    const VolumeRenderData vol = prepare_volume(io::read_volume(argv[1]));
    gpu::Context ctx(gpu::with_environment({}));
    const IgmHistogram occ = igm_histogram_gpu(ctx, vol, 256, 16);
    const std::vector<double> q = target_visibility(occ.counts, 256, TargetParams{});
    const std::vector<float> initial = proportional_opacity(occ.counts, 256, false);
    VisibilityParams vp;

    const auto t0 = Clock::now();
    GpuVisibility gv(ctx, vol, vp);
    const auto t1 = Clock::now();
    std::vector<double> steps;  // visibility + Newton update, from one evaluation to the next
    auto last = Clock::now();
    double first_evaluation = 0;
    bool first = true;
    std::vector<double> first_p;
    const NewtonResult r = optimize_opacity(
        [&](const std::vector<float>& corrected) {
            if (first) {
                write_raw(out + "/opacity_corrected.f32", corrected);
                last = Clock::now();
            }
            VisibilityBins v = gv.compute(corrected);
            const auto now = Clock::now();
            if (first) first_evaluation = seconds(last, now);
            if (!first) steps.push_back(seconds(last, now));
            if (first) first_p = v.distribution();
            first = false;
            last = now;
            return v;
        },
        initial, q, vp.step, NewtonParams{});
    const auto t2 = Clock::now();

    // The peer's inputs: levels as u16, the gradient magnitude channel as u8 (x fastest).
    std::vector<std::uint16_t> levels(static_cast<std::size_t>(vol.dims[0]) * vol.dims[1] * vol.dims[2]);
    for (std::size_t i = 0; i < levels.size(); ++i)
        levels[i] = vol.encoding.texel == TextureEncoding::Texel::unorm8 ? std::to_integer<std::uint16_t>(vol.levels[i])
                                                          : static_cast<std::uint16_t>(std::to_integer<std::uint16_t>(vol.levels[2 * i]) | std::to_integer<std::uint16_t>(vol.levels[2 * i + 1]) << 8);
    std::vector<std::uint8_t> gmag(levels.size());
    for (std::size_t i = 0; i < gmag.size(); ++i) gmag[i] = vol.gradient[4 * i + 3];
    write_raw(out + "/levels.u16", levels);
    write_raw(out + "/gmag.u8", gmag);
    write_raw(out + "/q.f64", q);
    write_raw(out + "/p_gpu.f64", first_p);

    std::vector<double> sorted = steps;
    std::sort(sorted.begin(), sorted.end());
    const RenderParams& p0 = gv.views()[0];
    nlohmann::json j = {{"volume", argv[1]},
                        {"dims", vol.dims},
                        {"max_level", vol.encoding.max_level},
                        {"intensity_map", {p0.intensity_map[0], p0.intensity_map[1]}},
                        {"rays_per_view", {p0.image[0], p0.image[1]}},
                        {"views", vp.views},
                        {"runs", gv.recorded_runs()},
                        {"setup_s", seconds(t0, t1)},
                        {"first_evaluation_s", first_evaluation},
                        {"step_median_s", sorted.empty() ? 0.0 : sorted[sorted.size() / 2]},
                        {"step_min_s", sorted.empty() ? 0.0 : sorted.front()},
                        {"optimization_s", seconds(t0, t2)},
                        {"js_divergence", r.js_divergence}};
    std::ofstream(out + "/vistf.json") << j.dump(2) << "\n";
    std::printf("%s\n", j.dump(2).c_str());
}
