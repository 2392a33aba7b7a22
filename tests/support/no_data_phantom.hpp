#pragma once
// Float phantoms with voxels that hold no data, as FSL and SPM write a masked brain.
#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/volume/volume.hpp"

namespace vistf::test {

/// An f32 volume with f(x, y, z) at each voxel.
template <class F>
Volume float_volume(std::array<std::size_t, 3> dims, const char* source, F f) {
    Volume v;
    v.dims = dims;
    v.type = ScalarType::f32;
    v.source = source;
    v.data.resize(v.voxel_count() * sizeof(float));
    float* p = reinterpret_cast<float*>(v.data.data());
    for (std::size_t z = 0; z < dims[2]; ++z)
        for (std::size_t y = 0; y < dims[1]; ++y)
            for (std::size_t x = 0; x < dims[0]; ++x) p[v.index(x, y, z)] = static_cast<float>(f(x, y, z));
    return v;
}

/// Values 100 + 2x + y (linear, so central and one-sided differences agree), NaN where
/// `hole(x, y, z)`.
template <class Hole>
Volume float_ramp_with_holes(std::array<std::size_t, 3> dims, Hole hole) {
    return float_volume(dims, "no-data phantom", [&](std::size_t x, std::size_t y, std::size_t z) {
        return hole(x, y, z) ? std::numeric_limits<double>::quiet_NaN() : static_cast<double>(100 + 2 * x + y);
    });
}

/// A sphere (radius 0.4 of the smallest side) of data in a NaN field, whose first voxel is
/// +inf and last -inf.
inline Volume masked_sphere(std::array<std::size_t, 3> d) {
    const double r = 0.4 * static_cast<double>(std::min({d[0], d[1], d[2]}));
    Volume v = float_volume(d, "masked sphere", [&](std::size_t x, std::size_t y, std::size_t z) {
        const double dx = x - (d[0] - 1) / 2.0, dy = y - (d[1] - 1) / 2.0, dz = z - (d[2] - 1) / 2.0;
        const double rr = std::sqrt(dx * dx + dy * dy + dz * dz);
        return rr < r ? 1000 - 40 * rr + 7 * std::sin(x * 0.7) * std::cos(y * 0.5) : std::numeric_limits<double>::quiet_NaN();
    });
    float* p = reinterpret_cast<float*>(v.data.data());
    p[0] = std::numeric_limits<float>::infinity();
    p[v.voxel_count() - 1] = -std::numeric_limits<float>::infinity();
    return v;
}

}  // namespace vistf::test
