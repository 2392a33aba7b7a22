#pragma once
// Neighbourhood operations shared by the voxel features (compute/cluster/voxel_features.cpp)
// and the rule attributes (compute/rules/attributes.cpp): the central-difference gradient and
// the moments of the values in a window. C++ twin of shaders/common/neighbourhood.glsl,
// operation for operation, so both round alike (the engine builds with -ffp-contract=off).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace vistf {

/// A volume's values as floats on its grid, x fastest; spacing in mm.
struct VoxelGrid {
    int nx, ny, nz;
    float hx, hy, hz;
    const float* v;
    float at(int x, int y, int z) const {
        return v[static_cast<std::size_t>(x) + static_cast<std::size_t>(nx) * (static_cast<std::size_t>(y) + static_cast<std::size_t>(ny) * static_cast<std::size_t>(z))];
    }
};

/// Central differences at (x, y, z) over the physical spacing, one-sided at the border.
struct CentralDifferences {
    int xm, xp, ym, yp, zm, zp;  ///< the neighbours either side, clamped to the volume
    float dx, dy, dz;            ///< mm between them (0 along an axis of one voxel)
    float gx, gy, gz;            ///< the gradient (0 along an axis of one voxel)
    float g2;                    ///< |g|^2
};

inline CentralDifferences central_differences(const VoxelGrid& g, int x, int y, int z) {
    CentralDifferences d;
    d.xm = std::max(x - 1, 0), d.xp = std::min(x + 1, g.nx - 1);
    d.ym = std::max(y - 1, 0), d.yp = std::min(y + 1, g.ny - 1);
    d.zm = std::max(z - 1, 0), d.zp = std::min(z + 1, g.nz - 1);
    d.dx = static_cast<float>(d.xp - d.xm) * g.hx, d.dy = static_cast<float>(d.yp - d.ym) * g.hy, d.dz = static_cast<float>(d.zp - d.zm) * g.hz;
    d.gx = d.dx > 0 ? (g.at(d.xp, y, z) - g.at(d.xm, y, z)) / d.dx : 0.0f;
    d.gy = d.dy > 0 ? (g.at(x, d.yp, z) - g.at(x, d.ym, z)) / d.dy : 0.0f;
    d.gz = d.dz > 0 ? (g.at(x, y, d.zp) - g.at(x, y, d.zm)) / d.dz : 0.0f;
    d.g2 = d.gx * d.gx + d.gy * d.gy + d.gz * d.gz;
    return d;
}

/// First-order statistics of the values in a window, population-normalised.
struct WindowStatistics {
    float count = 0;  ///< voxels in the window
    float mean = 0, var = 0, sd = 0;
    float m3 = 0, m4 = 0;  ///< central moments; 0 unless asked for
};

/// The statistics of the box (x, y, z) +- radius (the part inside the volume), c the centre's
/// value; `fourth`: also m3 and m4. `sample(v)` sees each value the window visits (the voxel
/// features' histogram), so that its loop need not be walked twice.
template <class Sample>
WindowStatistics window_statistics(const VoxelGrid& g, int x, int y, int z, const std::array<int, 3>& radius, float c, bool fourth, Sample&& sample) {
    const int x0 = std::max(x - radius[0], 0), x1 = std::min(x + radius[0], g.nx - 1);
    const int y0 = std::max(y - radius[1], 0), y1 = std::min(y + radius[1], g.ny - 1);
    const int z0 = std::max(z - radius[2], 0), z1 = std::min(z + radius[2], g.nz - 1);
    // Moments of d = v - c about the centre value c: small numbers, so float keeps them.
    float s1 = 0, s2 = 0, s3 = 0, s4 = 0;
    for (int k = z0; k <= z1; ++k)
        for (int j = y0; j <= y1; ++j)
            for (int i = x0; i <= x1; ++i) {
                const float s = g.at(i, j, k);
                const float d = s - c, d2 = d * d;
                s1 += d;
                s2 += d2;
                if (fourth) {
                    s3 += d2 * d;
                    s4 += d2 * d2;
                }
                sample(s);
            }
    WindowStatistics w;
    w.count = static_cast<float>((x1 - x0 + 1) * (y1 - y0 + 1) * (z1 - z0 + 1));
    const float mu = s1 / w.count, e2 = s2 / w.count, e3 = s3 / w.count, e4 = s4 / w.count;
    w.mean = c + mu;
    w.var = std::max(e2 - mu * mu, 0.0f);
    w.sd = std::sqrt(w.var);
    if (fourth) {
        w.m3 = e3 - 3.0f * mu * e2 + 2.0f * mu * mu * mu;
        w.m4 = e4 - 4.0f * mu * e3 + 6.0f * mu * mu * e2 - 3.0f * mu * mu * mu * mu;
    }
    return w;
}

}  // namespace vistf
