#pragma once
// Synthetic volumes with known structure for renderer tests.
#include <cmath>
#include <cstring>
#include <functional>
#include <random>
#include <vector>

#include "engine/volume/volume.hpp"

namespace vistf::test {

/// An f32 volume on anisotropic voxels (0.8 x 1.0 x 1.7 mm), sides as given (no multiple of a
/// workgroup, for the kernels' edges): f(x, y, z, r), r the distance from the centre in
/// voxels, plus Gaussian noise of `sigma` drawn from `seed` in x-fastest order.
inline Volume noisy_f32_phantom(std::array<std::size_t, 3> dims, std::uint32_t seed, float sigma,
                                const std::function<float(double, double, double, double)>& f) {
    Volume v;
    v.dims = dims;
    v.spacing = {0.8, 1.0, 1.7};
    v.type = ScalarType::f32;
    v.data.resize(v.voxel_count() * 4);
    std::mt19937 rng(seed);
    std::normal_distribution<float> noise(0, sigma);
    for (std::size_t z = 0; z < dims[2]; ++z)
        for (std::size_t y = 0; y < dims[1]; ++y)
            for (std::size_t x = 0; x < dims[0]; ++x) {
                const double r = std::hypot(x - dims[0] / 2.0, y - dims[1] / 2.0, z - dims[2] / 2.0);
                const float value = f(static_cast<double>(x), static_cast<double>(y), static_cast<double>(z), r) + noise(rng);
                std::memcpy(v.data.data() + 4 * v.index(x, y, z), &value, 4);
            }
    return v;
}

/// Opacities in [0, 0.2) per bin from `seed`; `some_transparent`: about a fifth of them 0.
inline std::vector<float> random_opacity(std::size_t bins, std::uint32_t seed, bool some_transparent = true) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 0.2f);
    std::vector<float> a(bins);
    for (auto& x : a) x = some_transparent && u(rng) < 0.04f ? 0.0f : u(rng);
    return a;
}

/// A u8 or i16 volume filled by f(x, y, z) -> value (clamped to the type).
inline Volume make_phantom(std::array<std::size_t, 3> dims, ScalarType type, const std::function<double(double, double, double)>& f,
                           std::array<double, 3> spacing = {1, 1, 1}) {
    Volume v;
    v.dims = dims;
    v.spacing = spacing;
    v.type = type;
    v.source = "phantom";
    v.data.resize(v.voxel_count() * scalar_size(type));
    for (std::size_t z = 0; z < dims[2]; ++z)
        for (std::size_t y = 0; y < dims[1]; ++y)
            for (std::size_t x = 0; x < dims[0]; ++x) {
                const double val = f(static_cast<double>(x), static_cast<double>(y), static_cast<double>(z));
                const std::size_t i = v.index(x, y, z);
                if (type == ScalarType::u8) v.data[i] = static_cast<std::byte>(std::clamp(std::lround(val), 0l, 255l));
                else {
                    const auto s = static_cast<std::int16_t>(std::clamp(std::lround(val), -32768l, 32767l));
                    std::memcpy(v.data.data() + 2 * i, &s, 2);
                }
            }
    return v;
}

inline double radius_from_centre(const std::array<std::size_t, 3>& d, double x, double y, double z) {
    const double cx = (d[0] - 1) / 2.0, cy = (d[1] - 1) / 2.0, cz = (d[2] - 1) / 2.0;
    return std::sqrt((x - cx) * (x - cx) + (y - cy) * (y - cy) + (z - cz) * (z - cz));
}

inline Volume sphere_phantom() {
    const std::array<std::size_t, 3> d{40, 36, 44};
    return make_phantom(d, ScalarType::u8, [d](double x, double y, double z) { return 255 - 14 * radius_from_centre(d, x, y, z); });
}

inline Volume shells_phantom() {
    const std::array<std::size_t, 3> d{48, 48, 48};
    return make_phantom(d, ScalarType::i16, [d](double x, double y, double z) {
        const double r = radius_from_centre(d, x, y, z);
        return (r > 18 && r < 21) ? 1000 : (r > 9 && r < 12) ? 2000 : (r < 4 ? 3000 : -500);
    }, {0.8, 0.8, 1.6});  // anisotropic voxels
}

inline Volume ramp_phantom() {
    const std::array<std::size_t, 3> d{64, 32, 24};
    return make_phantom(d, ScalarType::u8, [](double x, double, double) { return x * 4; });
}

inline Volume checkerboard_phantom() {
    const std::array<std::size_t, 3> d{32, 32, 32};
    return make_phantom(d, ScalarType::u8, [](double x, double y, double z) {
        return ((static_cast<int>(x) / 8 + static_cast<int>(y) / 8 + static_cast<int>(z) / 8) % 2) ? 200 : 30;
    });
}

}  // namespace vistf::test
