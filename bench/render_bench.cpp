// Render benchmark: 256^3 u8 into 512 x 512 at step 0.5 voxel, 10 frames with the camera
// rotating about the volume, (a) 1-D TF without shading, (b) 2-D TF with shading.
// Prints ms/frame (median, min-max) and nominal samples per second (the samples a plain
// ray caster takes between entry and exit, before skipping and early termination), and
// writes the volume and TF tables for the VTK peer (bench/vtk_render_bench.py).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>

#include "bench/bench_volume.hpp"
#include "engine/gpu/context.hpp"
#include "engine/render/gpu_renderer.hpp"
#include "engine/render/reference_renderer.hpp"
#include "engine/tf/presets.hpp"

using namespace vistf;

namespace {

double nominal_samples(const RenderParams& p) {
    // Ray-box lengths over all pixels, divided by the step.
    double total = 0;
    const float* e = p.eye;
    for (std::uint32_t y = 0; y < p.image[1]; ++y)
        for (std::uint32_t x = 0; x < p.image[0]; ++x) {
            const double sx = (2.0 * (x + 0.5) / p.image[0] - 1.0) * p.aspect, sy = 1.0 - 2.0 * (y + 0.5) / p.image[1];
            double o[3], d[3];
            for (int a = 0; a < 3; ++a) {
                const double off = (p.right[a] * sx + p.up[a] * sy) * p.half_height;
                o[a] = p.orthographic > 0.5 ? e[a] + off : e[a];
                d[a] = p.orthographic > 0.5 ? p.forward[a] : p.forward[a] + off;
            }
            const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
            double t0 = 0, t1 = 1e30;
            for (int a = 0; a < 3; ++a) {
                const double inv = 1.0 / (d[a] / n), h = 0.5 * p.extent[a];
                double ta = (-h - o[a]) * inv, tb = (h - o[a]) * inv;
                if (ta > tb) std::swap(ta, tb);
                t0 = std::max(t0, ta);
                t1 = std::min(t1, tb);
            }
            if (t1 > t0) total += (t1 - t0) / p.step;
        }
    return total;
}

void run(const char* label, GpuRenderer& r, const VolumeRenderData& vol, const TfRenderData& tfd, const RenderSettings& s) {
    r.set_transfer_function(tfd);
    std::vector<double> ms, cpu_ms;
    double samples = 0;
    for (int f = 0; f < 11; ++f) {  // frame 0 warms up (pipeline, caches) and is not counted
        CameraSpec cam;
        cam.azimuth_deg = 36.0 * f;
        cam.elevation_deg = 20;
        const RenderParams p = make_render_params(make_camera(cam, vol.extent), s, vol, tfd);
        const auto t0 = std::chrono::steady_clock::now();
        const std::clock_t c0 = std::clock();
        const RgbaImage img = r.render(p);
        const std::clock_t c1 = std::clock();
        const auto t1 = std::chrono::steady_clock::now();
        if (f == 0) continue;
        ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
        cpu_ms.push_back(1000.0 * static_cast<double>(c1 - c0) / CLOCKS_PER_SEC);
        samples += nominal_samples(p);
    }
    std::vector<double> sorted = ms;
    std::sort(sorted.begin(), sorted.end());
    const double median = (sorted[4] + sorted[5]) / 2;
    double sum = 0;
    for (double m : ms) sum += m;
    std::sort(cpu_ms.begin(), cpu_ms.end());
    std::printf("%-34s median %7.1f ms/frame  (min %7.1f, max %7.1f)  %6.0f M nominal samples/s  CPU time %6.1f ms/frame (all threads)\n",
                label, median, sorted.front(), sorted.back(), samples / (sum / 1000.0) / 1e6, (cpu_ms[4] + cpu_ms[5]) / 2);
}

}  // namespace

int main(int argc, char** argv) {
    const std::filesystem::path engine = argc > 1 ? argv[1] : "../shared/data/ct/engine.nii.gz";
    const std::filesystem::path out_dir = argc > 2 ? argv[2] : "build/bench";
    std::filesystem::create_directories(out_dir);
    const Volume v = bench::benchmark_volume(engine);
    std::printf("volume: %s, 256^3 u8; image 512x512; step 0.5 voxel; 10 frames rotating 36 deg\n", v.source.c_str());
    std::ofstream(out_dir / "volume256.raw", std::ios::binary).write(reinterpret_cast<const char*>(v.data.data()), static_cast<std::streamsize>(v.data.size()));

    const TransferFunction tf1 = *find_preset("ct-bone");
    // 2-D TF: the 1-D colours, opacity times a ramp in gradient magnitude (boundaries).
    TransferFunction tf2;
    tf2.intensity_bins = 256;
    tf2.gradient_bins = 16;
    for (std::uint32_t g = 0; g < 16; ++g)
        for (std::uint32_t i = 0; i < 256; ++i) {
            auto c = tf1.rgba[i];
            c[3] *= std::min(1.0f, (g + 0.5f) / 8.0f);
            tf2.rgba.push_back(c);
        }
    // Tables for the VTK peer: 256 RGBA rows, and the 16-entry gradient ramp.
    std::ofstream t(out_dir / "tf256.txt");
    for (const auto& c : tf1.rgba) t << c[0] << ' ' << c[1] << ' ' << c[2] << ' ' << c[3] << '\n';

    gpu::Context ctx(gpu::with_environment({}));
    std::printf("device: %s\n", ctx.device_name().c_str());
    const VolumeRenderData vol = prepare_volume(v);
    std::ofstream(out_dir / "gradient_max.txt") << vol.gradient_max << '\n';
    GpuRenderer r(ctx, vol);
    RenderSettings s;
    s.step = 0.5;
    s.shading = false;
    run("vistf GPU, 1-D TF, no shading", r, vol, prepare_tf(tf1, vol, s.step), s);
    s.shading = true;
    run("vistf GPU, 2-D TF, shading", r, vol, prepare_tf(tf2, vol, s.step), s);
    return 0;
}
