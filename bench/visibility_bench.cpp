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

#include "compute/autotf/auto_tf.hpp"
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

// When each stage ended and each Newton evaluation landed.
struct Stopwatch : Progress {
    mutable Clock::time_point visibility_ready{};
    mutable std::vector<Clock::time_point> evaluations;
    void report(std::string_view stage, double fraction) const override {
        if (stage == "visibility" && fraction == 1) visibility_ready = Clock::now();
        if (stage == "newton") evaluations.push_back(Clock::now());
    }
};

}  // namespace

int main(int argc, char** argv) {
    if (argc < 3 || (argc > 3 && std::string(argv[3]) != "device" && std::string(argv[3]) != "host")) {
        std::fprintf(stderr, "usage: visibility_bench VOLUME OUT_DIR [device|host]   (where the replay runs; default: auto-tf's choice)\n");
        return 2;
    }
    const std::string out = argv[2];
    const VolumeRenderData vol = prepare_volume(io::read_volume(argv[1]));
    gpu::Context ctx(gpu::with_environment({}));
    AutoTfParams params;  // auto-tf's defaults
    if (argc > 3) params.visibility.replay_on = std::string(argv[3]) == "host" ? VisibilityParams::ReplayOn::host : VisibilityParams::ReplayOn::device;
    Stopwatch watch;
    const AutoTfResult r = run_auto_tf(DeviceVolume(ctx, vol), params, watch);
    const VisibilityParams& vp = params.visibility;
    const std::vector<double>& q = r.q;
    write_raw(out + "/opacity_corrected.f32", corrected_opacity(proportional_opacity(r.histograms.occurrence.counts, kAutoTfIntensityBins, false), vp.step));
    const std::vector<double> first_p = r.newton->initial_visibility.distribution();
    // The first evaluation records the runs; each later one is a replay plus the host's update.
    const double first_evaluation = seconds(watch.visibility_ready, watch.evaluations.front());
    std::vector<double> steps;
    for (std::size_t k = 1; k < watch.evaluations.size(); ++k) steps.push_back(seconds(watch.evaluations[k - 1], watch.evaluations[k]));
    const std::vector<RenderParams> views = visibility_params(vol, vp);

    // The peer's inputs: levels as u16, the gradient magnitude channel as u8 (x fastest).
    std::vector<std::uint16_t> levels(static_cast<std::size_t>(vol.dims[0]) * vol.dims[1] * vol.dims[2]);
    for (std::size_t i = 0; i < levels.size(); ++i)
        levels[i] = static_cast<std::uint16_t>(level_at(vol.levels, vol.encoding.texel, i));
    std::vector<std::uint8_t> gmag(levels.size());
    for (std::size_t i = 0; i < gmag.size(); ++i) gmag[i] = vol.gradient[4 * i + 3];
    write_raw(out + "/levels.u16", levels);
    write_raw(out + "/gmag.u8", gmag);
    write_raw(out + "/q.f64", q);
    write_raw(out + "/p_gpu.f64", first_p);

    std::vector<double> sorted = steps;
    std::sort(sorted.begin(), sorted.end());
    const RenderParams& p0 = views[0];
    nlohmann::json j = {{"volume", argv[1]},
                        {"dims", vol.dims},
                        {"max_level", vol.encoding.max_level},
                        {"intensity_map", {p0.level_scale, p0.level_offset}},
                        {"rays_per_view", {p0.image[0], p0.image[1]}},
                        {"views", vp.views},
                        {"runs", r.visibility_runs},
                        {"setup_s", r.timings_s.visibility_setup},
                        {"first_evaluation_s", first_evaluation},
                        {"step_median_s", sorted.empty() ? 0.0 : sorted[sorted.size() / 2]},
                        {"step_min_s", sorted.empty() ? 0.0 : sorted.front()},
                        {"optimization_s", r.timings_s.optimization},
                        {"js_divergence", r.js_divergence()}};
    std::ofstream(out + "/vistf.json") << j.dump(2) << "\n";
    std::printf("%s\n", j.dump(2).c_str());
}
