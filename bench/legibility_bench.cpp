// How legible auto-tf's renderings are under each display rule (issue: "renderings a person
// can read"). For every volume given: auto-tf at default settings, the default view rendered
// over a transparent background, then shown by each rule; prints D_JS after Newton and of the
// TF shown (after the opacity level, compute/autotf/opacity_level.hpp), the level, the mean foreground luma
// (BT.601, pixels with grey > 8 of 255) and writes OUT_DIR/<volume>_rules.png, the rules left
// to right in the order of the table. The TF (and its D_JS) is the same for every rule.
//   legibility_bench [--tile N] OUT_DIR VOLUME...     (N: pixels per rule, default 384)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "compute/autotf/auto_tf.hpp"
#include "engine/gpu/context.hpp"
#include "engine/io/volume_reader.hpp"
#include "engine/render/exposure.hpp"
#include "engine/render/gpu_renderer.hpp"
#include "engine/render/image_io.hpp"

using namespace vistf;

namespace {

float luma(const float* p) { return 0.299f * p[0] + 0.587f * p[1] + 0.114f * p[2]; }

std::vector<float> foreground_lumas(const RgbaImage& img) {
    std::vector<float> out;
    for (std::size_t p = 0; p < img.rgba.size(); p += 4)
        if (img.rgba[p + 3] >= kForegroundAlpha) out.push_back(luma(&img.rgba[p]));
    return out;
}

double quantile(std::vector<float> v, double q) {
    if (v.empty()) return 0;
    const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1));
    std::nth_element(v.begin(), v.begin() + k, v.end());
    return v[static_cast<std::size_t>(k)];
}

// Exponential tone curve 1 - exp(-k c) with k putting the median foreground luma at 0.5.
RgbaImage tone_mapped(RgbaImage img) {
    const double median = quantile(foreground_lumas(img), 0.5);
    const float k = median > 0 ? static_cast<float>(std::log(2.0) / median) : 1.0f;
    for (std::size_t p = 0; p < img.rgba.size(); p += 4)
        for (int c = 0; c < 3; ++c) img.rgba[p + c] = 1.0f - std::exp(-k * img.rgba[p + c]);
    return img;
}

// Display alpha 1 - (1 - a)^g (the optical depth of every ray times g), colour c / a kept:
// g puts the median foreground opacity at `target`.
RgbaImage depth_scaled(RgbaImage img, double target) {
    std::vector<float> alphas;
    for (std::size_t p = 0; p < img.rgba.size(); p += 4)
        if (img.rgba[p + 3] >= kForegroundAlpha) alphas.push_back(img.rgba[p + 3]);
    const double median = quantile(alphas, 0.5);
    const double g = median > 0 && median < 1 ? std::clamp(std::log(1 - target) / std::log(1 - median), 1.0, 64.0) : 1.0;
    for (std::size_t p = 0; p < img.rgba.size(); p += 4) {
        const float a = img.rgba[p + 3];
        if (a <= 0) continue;
        const float ad = 1.0f - std::pow(1.0f - std::min(a, 0.999999f), static_cast<float>(g));
        for (int c = 0; c < 3; ++c) img.rgba[p + c] = std::min(img.rgba[p + c] / a, 1.0f) * ad;
        img.rgba[p + 3] = ad;
    }
    return img;
}

RgbaImage with_gain(const RgbaImage& img, double gain) {
    std::vector<RgbaImage> one{img};
    expose(one, gain, {0, 0, 0, 1});
    return one[0];
}

}  // namespace

int main(int argc, char** argv) {
    std::uint32_t tile = 384;
    int first = 1;
    if (argc > 2 && std::string(argv[1]) == "--tile") {
        tile = static_cast<std::uint32_t>(std::stoul(argv[2]));
        first = 3;
    }
    if (argc < first + 2) {
        std::fprintf(stderr, "usage: legibility_bench [--tile N] OUT_DIR VOLUME...\n");
        return 2;
    }
    const std::filesystem::path out = argv[first];
    std::filesystem::create_directories(out);
    gpu::Context ctx(gpu::with_environment({}));
    std::printf("| volume | D_JS, Newton | D_JS shown | opacity scale | none | auto: metered to 115 (default) | mean -> 0.5 | tone (median -> 0.5) | depth, median a -> 0.5 | depth, median a -> 0.7 | auto gain |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (int i = first + 1; i < argc; ++i) {
        const std::string path = argv[i];
        const VolumeRenderData vol = prepare_volume(io::read_volume(path));
        const DeviceVolume device(ctx, vol);
        const AutoTfResult r = run_auto_tf(device, AutoTfParams{});
        RenderSettings s;
        s.width = s.height = tile;
        s.background = {0, 0, 0, 0};
        const TfRenderData tfd = prepare_tf(r.tf, vol, s.step);
        GpuRenderer renderer(device);
        renderer.set_transfer_function(tfd);
        const RgbaImage raw = renderer.render(make_render_params(make_camera(CameraSpec{}, vol.extent), s, vol, tfd));
        const double mean = [&] {
            const auto l = foreground_lumas(raw);
            double sum = 0;
            for (float x : l) sum += x;
            return l.empty() ? 0.0 : sum / static_cast<double>(l.size());
        }();
        const double auto_gain = automatic_gain({raw});
        const std::vector<RgbaImage> shown = {with_gain(raw, 1), with_gain(raw, 0), with_gain(raw, mean > 0 ? std::clamp(0.5 / mean, 1.0, 8.0) : 1),
                                              with_gain(tone_mapped(raw), 1), with_gain(depth_scaled(raw, 0.5), 1), with_gain(depth_scaled(raw, 0.7), 1)};
        std::string name = std::filesystem::path(path).filename().string();
        name = name.substr(0, name.find('.'));
        std::printf("| %s | %.4f | %.4f | %.2f |", name.c_str(), r.js_divergence().back(), r.js_divergence_shown(), r.level->scale);
        for (const auto& img : shown) std::printf(" %.0f |", foreground_luma({img}));
        std::printf(" %.2f |\n", auto_gain);
        std::fflush(stdout);
        write_png(out / (name + "_rules.png"), contact_sheet(shown, 3));
    }
    return 0;
}
