#pragma once
// The CPU side of shaders/common/raycast_common.glsl: the same ray setup and trilinear
// sampling in float arithmetic, shared by the reference renderer and the reference
// visibility accumulation.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "engine/render/render_inputs.hpp"

namespace vistf::reference {

struct V3 {
    float x, y, z;
};
inline V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator*(V3 a, float s) { return {a.x * s, a.y * s, a.z * s}; }
inline V3 mul(V3 a, V3 b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
inline V3 div(V3 a, V3 b) { return {a.x / b.x, a.y / b.y, a.z / b.z}; }
inline float dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V3 v3(const float* f) { return {f[0], f[1], f[2]}; }
inline float mixf(float a, float b, float t) { return a * (1.0f - t) + b * t; }

inline std::uint32_t pcg_hash(std::uint32_t v) {
    const std::uint32_t state = v * 747796405u + 2891336453u;
    const std::uint32_t word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}
inline float hash01(std::uint32_t i, std::uint32_t seed) { return static_cast<float>(pcg_hash(i ^ pcg_hash(seed)) >> 8) * (1.0f / 16777216.0f); }

inline float safe_inv(float d) { return std::fabs(d) > 1e-12f ? 1.0f / d : 1e12f; }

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
    /// Raw level (0 ... max level), as float(texelFetch(...)) of the integer texture.
    float level(std::size_t i) const {
        return static_cast<float>(level_at(v_.levels, v_.encoding.texel, i));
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
            auto g = [&](int dx, int dy, int dz) { return static_cast<float>(v_.gradient[4 * index(x + dx, y + dy, z + dz) + ch]); };
            const float x00 = mixf(g(0, 0, 0), g(1, 0, 0), wx), x10 = mixf(g(0, 1, 0), g(1, 1, 0), wx),
                        x01 = mixf(g(0, 0, 1), g(1, 0, 1), wx), x11 = mixf(g(0, 1, 1), g(1, 1, 1), wx);
            out[ch] = mixf(mixf(x00, x10, wy), mixf(x01, x11, wy), wz) * (1.0f / 255.0f);
        }
        return out;
    }
    std::size_t nearest(V3 v) const {
        return index(static_cast<int>(std::floor(v.x + 0.5f)), static_cast<int>(std::floor(v.y + 0.5f)), static_cast<int>(std::floor(v.z + 0.5f)));
    }
    /// smooth_label of shaders/common/raycast_common.glsl on `ids` (one per voxel): of the 8
    /// neighbours' ids, the one of the largest summed trilinear weight, ties to the smaller id.
    std::uint16_t smooth_label(const std::vector<std::uint16_t>& ids, V3 v) const {
        const float fx = std::floor(v.x), fy = std::floor(v.y), fz = std::floor(v.z);
        const float w[3] = {v.x - fx, v.y - fy, v.z - fz};
        const int x = static_cast<int>(fx), y = static_cast<int>(fy), z = static_cast<int>(fz);
        std::uint16_t id[8];
        float weight[8];
        for (int k = 0; k < 8; ++k) {
            const int o[3] = {k & 1, (k >> 1) & 1, k >> 2};
            id[k] = ids[index(x + o[0], y + o[1], z + o[2])];
            const float wx = o[0] == 1 ? w[0] : 1.0f - w[0], wy = o[1] == 1 ? w[1] : 1.0f - w[1], wz = o[2] == 1 ? w[2] : 1.0f - w[2];
            const float wxy = wx * wy;
            weight[k] = wxy * wz;
        }
        std::uint16_t best = id[0];
        float best_membership = -1.0f;
        for (int a = 0; a < 8; ++a) {
            float m = 0.0f;
            for (int b = 0; b < 8; ++b)
                if (id[b] == id[a]) m += weight[b];
            if (m > best_membership || (m == best_membership && id[a] < best)) {
                best_membership = m;
                best = id[a];
            }
        }
        return best;
    }
    /// Whether the nearest voxel has no data (FLAG_NO_DATA's test in the shaders).
    bool no_data(V3 v) const { return !v_.no_data.empty() && v_.no_data[nearest(v)] != 0; }

private:
    const VolumeRenderData& v_;
    int nx_, ny_, nz_;
    float inv_max_;
};


/// The ray of pixel (px, py), as camera_ray in raycast_common.glsl.
inline void camera_ray(const RenderParams& p, std::uint32_t px, std::uint32_t py, V3& origin, V3& dir) {
    const float sx = (2.0f * (static_cast<float>(px) + 0.5f) / static_cast<float>(p.image[0]) - 1.0f) * p.aspect;
    const float sy = 1.0f - 2.0f * (static_cast<float>(py) + 0.5f) / static_cast<float>(p.image[1]);
    const V3 offset = v3(p.right) * sx + v3(p.up) * sy;
    if (p.orthographic > 0.5f) {
        origin = v3(p.eye) + offset * p.half_height;
        dir = v3(p.forward);
    } else {
        origin = v3(p.eye);
        const V3 d = v3(p.forward) + offset * p.half_height;
        dir = d * (1.0f / std::sqrt(dot(d, d)));
    }
}

/// Entry and exit distances through the box [-half, half], as clip_to_box.
inline void clip_to_box(const RenderParams& p, V3 origin, V3 dir, V3 half, float& t_near, float& t_far) {
    const V3 inv = p.orthographic > 0.5f ? v3(p.inv_dir) : V3{safe_inv(dir.x), safe_inv(dir.y), safe_inv(dir.z)};
    const V3 t0 = mul(V3{-half.x, -half.y, -half.z} - origin, inv), t1 = mul(half - origin, inv);
    t_near = std::max(std::max(std::min(t0.x, t1.x), std::min(t0.y, t1.y)), std::max(std::min(t0.z, t1.z), 0.0f));
    t_far = std::min(std::min(std::max(t0.x, t1.x), std::max(t0.y, t1.y)), std::max(t0.z, t1.z));
}

/// A pixel's ray in voxel coordinates, as raycast.comp and visibility_ray.glsl set it up:
/// sample k lies at o_v + d_v * (t_start + k * step) until t_far; hit false when the ray
/// misses the box. `seed` picks the jitter (the renderer's seed, plus the view for visibility).
struct VoxelRay {
    bool hit = false;
    float t_start = 0, t_far = 0, step = 0;
    V3 o_v{}, d_v{};
    V3 dir{};  ///< in world space (the headlight's direction)
};

inline VoxelRay voxel_ray(const RenderParams& p, std::uint32_t px, std::uint32_t py, std::uint32_t seed) {
    VoxelRay r;
    V3 origin, dir;
    float t_near, t_far;
    camera_ray(p, px, py, origin, dir);
    r.dir = dir;
    const V3 half = v3(p.extent) * 0.5f;
    clip_to_box(p, origin, dir, half, t_near, t_far);
    if (!(t_near < t_far)) return r;
    r.hit = true;
    r.step = p.step;
    const float jitter = (p.flags & flag_jitter) ? hash01(px + p.image[0] * py, seed) : 0.0f;
    r.t_start = t_near + jitter * r.step;
    r.t_far = t_far;
    r.o_v = mul(origin + half, v3(p.inv_spacing)) - V3{0.5f, 0.5f, 0.5f};
    r.d_v = mul(dir, v3(p.inv_spacing));
    return r;
}

}  // namespace vistf::reference
