#pragma once
// Volumes larger than a storage buffer go through a kernel in z-slabs: each slab's output
// slices with `halo` slices either side for the kernel's neighbourhood, sized so that its
// input and its output each fit in half the device's storage-buffer range.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/gpu/context.hpp"

namespace vistf::gpu {

struct ZSlab {
    std::size_t z0 = 0, z1 = 0;  ///< output slices [z0, z1)
    std::size_t lo = 0, hi = 0;  ///< stored input slices [lo, hi), z0 - halo .. z1 + halo within the volume
};

/// Throws DeviceError when one slice with its halo does not fit.
std::vector<ZSlab> z_slabs(const Context& ctx, std::size_t nx, std::size_t ny, std::size_t nz, std::size_t halo,
                           std::size_t input_bytes_per_voxel, std::size_t output_bytes_per_voxel);

}  // namespace vistf::gpu
