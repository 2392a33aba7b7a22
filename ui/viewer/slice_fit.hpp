#pragma once
// Where a slice's voxels land in a slice view: the slice normal to `axis` fitted into
// width x height with the voxel spacing's aspect, centred (letterboxed). Columns run along
// axis u to the right, rows along axis w upwards (row 0 of the picture is the top). The
// scene draws slices by it and the rules tab paints through it, so a brush lands where the
// pointer is.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

namespace vistf::viewer {

struct SliceFit {
    int u = 0, w = 1;                  ///< the volume axes to the right and upwards
    std::uint32_t x0 = 0, y0 = 0;      ///< the picture's corner in the view
    std::uint32_t pw = 1, ph = 1;      ///< its size
    std::size_t nu = 1, nw = 1;        ///< voxels along u and w
};

inline SliceFit slice_fit(const std::array<std::size_t, 3>& dims, const std::array<double, 3>& spacing, int axis, std::uint32_t width, std::uint32_t height) {
    SliceFit f;
    f.u = axis == 0 ? 1 : 0;
    f.w = axis == 2 ? 1 : 2;
    f.nu = dims[static_cast<std::size_t>(f.u)];
    f.nw = dims[static_cast<std::size_t>(f.w)];
    const double mm_u = f.nu * spacing[static_cast<std::size_t>(f.u)], mm_w = f.nw * spacing[static_cast<std::size_t>(f.w)];
    const double scale = std::min(width / mm_u, height / mm_w);  // pixels per mm
    f.pw = static_cast<std::uint32_t>(std::clamp(mm_u * scale, 1.0, double(std::max(width, 1u))));
    f.ph = static_cast<std::uint32_t>(std::clamp(mm_w * scale, 1.0, double(std::max(height, 1u))));
    f.x0 = (std::max(width, f.pw) - f.pw) / 2;
    f.y0 = (std::max(height, f.ph) - f.ph) / 2;
    return f;
}

/// The voxel (column along u, row along w) drawn at picture pixel (px, py) of the picture.
inline std::array<std::size_t, 2> voxel_of_pixel(const SliceFit& f, std::uint32_t px, std::uint32_t py) {
    return {std::min<std::size_t>(static_cast<std::size_t>((px + 0.5) * f.nu / f.pw), f.nu - 1),
            std::min<std::size_t>(static_cast<std::size_t>((f.ph - 1 - py + 0.5) * f.nw / f.ph), f.nw - 1)};
}

/// Continuous voxel coordinates (voxel centres at integers) under view point (x, y), where
/// (0, 0) is the view's top-left corner; nullopt off the picture.
inline std::optional<std::array<double, 2>> voxel_at(const SliceFit& f, double x, double y) {
    const double px = x - f.x0, py = y - f.y0;
    if (px < 0 || py < 0 || px >= f.pw || py >= f.ph) return std::nullopt;
    return std::array<double, 2>{px * f.nu / f.pw - 0.5, (f.ph - py) * f.nw / f.ph - 0.5};
}

}  // namespace vistf::viewer
