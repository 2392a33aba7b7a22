#include "engine/render/reference_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <thread>

namespace vistf {

namespace {

struct V3 {
    float x, y, z;
};
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator*(V3 a, float s) { return {a.x * s, a.y * s, a.z * s}; }
V3 mul(V3 a, V3 b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
V3 div(V3 a, V3 b) { return {a.x / b.x, a.y / b.y, a.z / b.z}; }
float dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
V3 v3(const float* f) { return {f[0], f[1], f[2]}; }
float mixf(float a, float b, float t) { return a * (1.0f - t) + b * t; }

std::uint32_t pcg_hash(std::uint32_t v) {
    const std::uint32_t state = v * 747796405u + 2891336453u;
    const std::uint32_t word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}
float hash01(std::uint32_t i, std::uint32_t seed) { return static_cast<float>(pcg_hash(i ^ pcg_hash(seed)) >> 8) * (1.0f / 16777216.0f); }

float safe_inv(float d) { return std::fabs(d) > 1e-12f ? 1.0f / d : 1e12f; }

class Sampler {
public:
    Sampler(const VolumeRenderData& v) : v_(v), nx_(static_cast<int>(v.dims[0])), ny_(static_cast<int>(v.dims[1])), nz_(static_cast<int>(v.dims[2])) {
        inv_max_ = 1.0f / static_cast<float>(v.encoding.max_level);
    }
    std::size_t index(int x, int y, int z) const {
        x = std::clamp(x, 0, nx_ - 1);
        y = std::clamp(y, 0, ny_ - 1);
        z = std::clamp(z, 0, nz_ - 1);
        return static_cast<std::size_t>(x) + static_cast<std::size_t>(nx_) * (static_cast<std::size_t>(y) + static_cast<std::size_t>(ny_) * static_cast<std::size_t>(z));
    }
    float level(std::size_t i) const {
        if (v_.encoding.texel == TextureEncoding::Texel::unorm8) return static_cast<float>(static_cast<std::uint8_t>(v_.levels[i])) * inv_max_;
        std::uint16_t q;
        std::memcpy(&q, v_.levels.data() + 2 * i, 2);
        return static_cast<float>(q) * inv_max_;
    }
    float trilinear_level(V3 v) const {
        const float fx = std::floor(v.x), fy = std::floor(v.y), fz = std::floor(v.z);
        const float wx = v.x - fx, wy = v.y - fy, wz = v.z - fz;
        const int x = static_cast<int>(fx), y = static_cast<int>(fy), z = static_cast<int>(fz);
        const float c000 = level(index(x, y, z)), c100 = level(index(x + 1, y, z)), c010 = level(index(x, y + 1, z)),
                    c110 = level(index(x + 1, y + 1, z)), c001 = level(index(x, y, z + 1)), c101 = level(index(x + 1, y, z + 1)),
                    c011 = level(index(x, y + 1, z + 1)), c111 = level(index(x + 1, y + 1, z + 1));
        const float x00 = mixf(c000, c100, wx), x10 = mixf(c010, c110, wx), x01 = mixf(c001, c101, wx), x11 = mixf(c011, c111, wx);
        return mixf(mixf(x00, x10, wy), mixf(x01, x11, wy), wz);
    }
    std::array<float, 4> trilinear_gradient(V3 v) const {
        const float fx = std::floor(v.x), fy = std::floor(v.y), fz = std::floor(v.z);
        const float wx = v.x - fx, wy = v.y - fy, wz = v.z - fz;
        const int x = static_cast<int>(fx), y = static_cast<int>(fy), z = static_cast<int>(fz);
        std::array<float, 4> out{};
        for (int ch = 0; ch < 4; ++ch) {
            auto g = [&](int dx, int dy, int dz) { return static_cast<float>(v_.gradient[4 * index(x + dx, y + dy, z + dz) + ch]) / 255.0f; };
            const float x00 = mixf(g(0, 0, 0), g(1, 0, 0), wx), x10 = mixf(g(0, 1, 0), g(1, 1, 0), wx),
                        x01 = mixf(g(0, 0, 1), g(1, 0, 1), wx), x11 = mixf(g(0, 1, 1), g(1, 1, 1), wx);
            out[ch] = mixf(mixf(x00, x10, wy), mixf(x01, x11, wy), wz);
        }
        return out;
    }
    std::size_t nearest(V3 v) const {
        return index(static_cast<int>(std::floor(v.x + 0.5f)), static_cast<int>(std::floor(v.y + 0.5f)), static_cast<int>(std::floor(v.z + 0.5f)));
    }

private:
    const VolumeRenderData& v_;
    int nx_, ny_, nz_;
    float inv_max_;
};

std::array<float, 4> render_pixel(const Sampler& s, const VolumeRenderData& vol, const TfRenderData& tf, const RenderParams& p,
                                  std::uint32_t px, std::uint32_t py) {
    const std::uint32_t flags = p.image[3];
    const float sx = (2.0f * (static_cast<float>(px) + 0.5f) / static_cast<float>(p.image[0]) - 1.0f) * p.right[3];
    const float sy = 1.0f - 2.0f * (static_cast<float>(py) + 0.5f) / static_cast<float>(p.image[1]);
    V3 origin, dir;
    const V3 offset = v3(p.right) * sx + v3(p.up) * sy;
    if (p.eye[3] > 0.5f) {
        origin = v3(p.eye) + offset * p.forward[3];
        dir = v3(p.forward);
    } else {
        origin = v3(p.eye);
        const V3 d = v3(p.forward) + offset * p.forward[3];
        dir = d * (1.0f / std::sqrt(dot(d, d)));
    }
    const V3 half = v3(p.extent) * 0.5f;
    const V3 inv{safe_inv(dir.x), safe_inv(dir.y), safe_inv(dir.z)};
    const V3 t0 = mul(V3{-half.x, -half.y, -half.z} - origin, inv), t1 = mul(half - origin, inv);
    const float t_near = std::max(std::max(std::min(t0.x, t1.x), std::min(t0.y, t1.y)), std::max(std::min(t0.z, t1.z), 0.0f));
    const float t_far = std::min(std::min(std::max(t0.x, t1.x), std::max(t0.y, t1.y)), std::max(t0.z, t1.z));

    float r = 0, g = 0, b = 0, a = 0;
    if (t_near < t_far) {
        const float step = p.up[3];
        const float jitter = (flags & flag_jitter) ? hash01(px + p.image[0] * py, p.image[2]) : 0.0f;
        const float t_start = t_near + jitter * step;
        const V3 o_v = div(origin + half, v3(p.spacing)) - V3{0.5f, 0.5f, 0.5f};
        const V3 d_v = div(dir, v3(p.spacing));
        for (std::uint32_t k = 0;; ++k) {
            const float t = t_start + static_cast<float>(k) * step;
            if (t > t_far) break;
            const V3 v = o_v + d_v * t;
            const float level = s.trilinear_level(v);
            const float intensity = std::clamp(level * p.intensity_map[0] + p.intensity_map[1], 0.0f, 1.0f);
            const std::uint32_t bi = std::min(static_cast<std::uint32_t>(intensity * static_cast<float>(p.tf_dims[0])), p.tf_dims[0] - 1);
            std::array<float, 4> grad{};
            std::uint32_t bg = 0;
            if (flags & flag_gradient) {
                grad = s.trilinear_gradient(v);
                bg = std::min(static_cast<std::uint32_t>(grad[3] * static_cast<float>(p.tf_dims[1])), p.tf_dims[1] - 1);
            }
            const float* tc = &tf.table[4 * (bi + std::size_t{p.tf_dims[0]} * bg)];
            std::array<float, 4> c{tc[0], tc[1], tc[2], tc[3]};
            if (flags & (flag_labels_replace | flag_labels_modulate | flag_multiplier)) {
                const std::size_t nearest = s.nearest(v);
                if (flags & (flag_labels_replace | flag_labels_modulate)) {
                    const std::uint16_t id = vol.labels->ids[nearest];
                    const std::array<float, 4> lc = id < p.tf_dims[2] ? vol.labels->rgba[id] : std::array<float, 4>{0, 0, 0, 0};
                    for (int ch = 0; ch < 4; ++ch) c[ch] = (flags & flag_labels_replace) ? lc[ch] : c[ch] * lc[ch];
                }
                if (flags & flag_multiplier) c[3] = std::clamp(c[3] * (*vol.opacity_multiplier)[nearest], 0.0f, 1.0f);
            }
            if (c[3] > 0.0f) {
                const float alpha = c[3];  // corrected for the step in TfRenderData::table
                float cr = c[0], cg = c[1], cb = c[2];
                if ((flags & flag_shading) && grad[3] >= p.intensity_map[2]) {
                    V3 n{grad[0] * 2.0f - 1.0f, grad[1] * 2.0f - 1.0f, grad[2] * 2.0f - 1.0f};
                    const float len = std::sqrt(dot(n, n));
                    if (len > 1e-3f) {
                        n = n * (1.0f / len);
                        const float ndl = std::fabs(dot(n, dir));
                        const float spec = p.lighting[2] * std::pow(ndl, p.intensity_map[3]);
                        const float k_light = p.lighting[0] + p.lighting[1] * ndl;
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
                if (a >= p.spacing[3]) break;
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
    const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < threads; ++t)
        pool.emplace_back([&, t] {
            for (std::uint32_t y = t; y < img.height; y += threads)
                for (std::uint32_t x = 0; x < img.width; ++x) {
                    const auto c = render_pixel(sampler, vol, tf, p, x, y);
                    std::copy(c.begin(), c.end(), img.rgba.begin() + 4 * (x + std::size_t{img.width} * y));
                }
        });
    for (auto& th : pool) th.join();
    return img;
}

}  // namespace vistf
