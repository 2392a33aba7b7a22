#pragma once
// Synthetic volumes with known structure for renderer tests.
#include <cmath>
#include <cstring>
#include <functional>

#include "engine/volume/volume.hpp"

namespace vistf::test {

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
