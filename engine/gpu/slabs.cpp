#include "engine/gpu/slabs.hpp"

#include <algorithm>
#include <string>

#include "engine/util/errors.hpp"

namespace vistf::gpu {

std::vector<ZSlab> z_slabs(const Context& ctx, std::size_t nx, std::size_t ny, std::size_t nz, std::size_t halo,
                           std::size_t input_bytes, std::size_t output_bytes) {
    const std::uint64_t limit = std::min<std::uint64_t>(ctx.limits().maxStorageBufferRange, ctx.max_allocation()) / 2;
    const std::size_t slice = nx * ny;
    const std::size_t in_slice = slice * input_bytes, out_slice = slice * std::max<std::size_t>(output_bytes, 1);
    if ((2 * halo + 1) * in_slice > limit || out_slice > limit)
        throw DeviceError(ctx.device_name() + ": one slice of " + std::to_string(nx) + "x" + std::to_string(ny) +
                          " voxels with its neighbourhood exceeds the storage-buffer limit");
    const std::size_t per_slab = std::max<std::size_t>(1, std::min<std::size_t>(limit / in_slice - 2 * halo, limit / out_slice));
    std::vector<ZSlab> slabs;
    for (std::size_t z = 0; z < nz; z += per_slab) {
        ZSlab s;
        s.z0 = z;
        s.z1 = std::min(nz, z + per_slab);
        s.lo = z >= halo ? z - halo : 0;
        s.hi = std::min(nz, s.z1 + halo);
        slabs.push_back(s);
    }
    return slabs;
}

SlabExtent largest_slab(std::span<const ZSlab> slabs) {
    SlabExtent e;
    for (const auto& s : slabs) {
        e.input_slices = std::max(e.input_slices, s.hi - s.lo);
        e.output_slices = std::max(e.output_slices, s.z1 - s.z0);
    }
    return e;
}

void for_each_slab(std::span<const ZSlab> slabs, const Progress& progress, SlabStage names, const std::function<void(const ZSlab&)>& work) {
    const double nz = slabs.empty() ? 1.0 : static_cast<double>(slabs.back().z1);
    for (const auto& s : slabs) {
        progress.throw_if_cancelled(names.task);
        progress.report(names.stage, static_cast<double>(s.z0) / nz);
        work(s);
    }
    progress.report(names.stage, 1);
}

}  // namespace vistf::gpu
