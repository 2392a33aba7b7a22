#include "engine/render/reference_renderer.hpp"

#include "engine/util/parallel.hpp"

#include "engine/render/reference_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace vistf {

namespace {

using namespace reference;

std::array<float, 4> render_pixel(const Sampler& s, const VolumeRenderData& vol, const TfRenderData& tf, const RenderParams& p,
                                  std::uint32_t px, std::uint32_t py) {
    const std::uint32_t flags = p.flags;
    const VoxelRay ray = voxel_ray(p, px, py, p.seed);
    const V3 dir = ray.dir;

    float r = 0, g = 0, b = 0, a = 0;
    if (ray.hit) {
        const float step = ray.step, t_start = ray.t_start, t_far = ray.t_far;
        const V3 o_v = ray.o_v, d_v = ray.d_v;
        for (std::uint32_t k = 0;; ++k) {
            const float t = t_start + static_cast<float>(k) * step;
            if (t > t_far - kExitMargin * step) break;
            const V3 v = o_v + d_v * t;
            if ((flags & flag_no_data) && s.no_data(v)) continue;  // no data: transparent
            const float level = s.trilinear_level(v);
            const float intensity = std::clamp(level * p.level_scale + p.level_offset, 0.0f, 1.0f);
            const std::uint32_t bi = std::min(static_cast<std::uint32_t>(intensity * static_cast<float>(p.intensity_bins)), p.intensity_bins - 1);
            std::array<float, 4> grad{};
            std::uint32_t bg = 0;
            if (flags & flag_gradient) {
                grad = s.trilinear_gradient(v);
                bg = std::min(static_cast<std::uint32_t>(grad[3] * static_cast<float>(p.gradient_bins)), p.gradient_bins - 1);
            }
            const float* tc = &tf.table[4 * (bi + std::size_t{p.intensity_bins} * bg)];
            std::array<float, 4> c{tc[0], tc[1], tc[2], tc[3]};
            if (flags & (flag_labels_replace | flag_labels_modulate | flag_multiplier)) {
                const std::size_t nearest = s.nearest(v);
                if (flags & (flag_labels_replace | flag_labels_modulate)) {
                    const std::uint16_t id = (flags & flag_labels_smooth) ? s.smooth_label(vol.labels->ids, v) : vol.labels->ids[nearest];
                    const std::array<float, 4> lc = id < p.label_count ? vol.labels->rgba[id] : std::array<float, 4>{0, 0, 0, 0};
                    for (int ch = 0; ch < 4; ++ch) c[ch] = (flags & flag_labels_replace) ? lc[ch] : c[ch] * lc[ch];
                }
                if (flags & flag_multiplier) c[3] = std::clamp(c[3] * (*vol.opacity_multiplier)[nearest], 0.0f, 1.0f);
            }
            if (c[3] > 0.0f) {
                const float alpha = c[3];  // corrected for the step in TfRenderData::table
                float cr = c[0], cg = c[1], cb = c[2];
                if ((flags & flag_shading) && grad[3] >= p.shade_threshold) {
                    V3 n{grad[0] * 2.0f - 1.0f, grad[1] * 2.0f - 1.0f, grad[2] * 2.0f - 1.0f};
                    const float len = std::sqrt(dot(n, n));
                    if (len > 1e-3f) {
                        n = n * (1.0f / len);
                        const float ndl = std::fabs(dot(n, dir));
                        const float spec = p.specular * std::pow(ndl, p.shininess);
                        const float k_light = p.ambient + p.diffuse * ndl;
                        cr = std::min(cr * k_light + spec, 1.0f);
                        cg = std::min(cg * k_light + spec, 1.0f);
                        cb = std::min(cb * k_light + spec, 1.0f);
                    }
                }
                const float w = (1.0f - a) * alpha;
                r += w * cr;
                g += w * cg;
                b += w * cb;
                a += w;
                if (a >= p.termination_opacity) break;
            }
        }
    }
    return {r + (1.0f - a) * p.background[0], g + (1.0f - a) * p.background[1], b + (1.0f - a) * p.background[2], a + (1.0f - a) * p.background[3]};
}

}  // namespace

RgbaImage render_reference(const VolumeRenderData& vol, const TfRenderData& tf, const RenderParams& p) {
    RgbaImage img;
    img.width = p.image[0];
    img.height = p.image[1];
    img.rgba.resize(4 * std::size_t{img.width} * img.height);
    const Sampler sampler(vol);
    on_each_worker(worker_count(), [&](unsigned t, unsigned threads) {
        for (std::uint32_t y = t; y < img.height; y += threads)
            for (std::uint32_t x = 0; x < img.width; ++x) {
                const auto c = render_pixel(sampler, vol, tf, p, x, y);
                std::copy(c.begin(), c.end(), img.rgba.begin() + 4 * (x + std::size_t{img.width} * y));
            }
    });
    return img;
}

}  // namespace vistf
