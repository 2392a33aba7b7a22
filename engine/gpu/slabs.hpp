#pragma once
// Volumes larger than a storage buffer go through a kernel in z-slabs: each slab's output
// slices with `halo` slices either side for the kernel's neighbourhood, sized so that its
// input and its output each fit in half the device's storage-buffer range.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string_view>
#include <vector>

#include "engine/gpu/barriers.hpp"
#include "engine/gpu/compute_pipeline.hpp"
#include "engine/gpu/context.hpp"
#include "engine/util/progress.hpp"

namespace vistf::gpu {

struct ZSlab {
    std::size_t z0 = 0, z1 = 0;  ///< output slices [z0, z1)
    std::size_t lo = 0, hi = 0;  ///< stored input slices [lo, hi), z0 - halo .. z1 + halo within the volume
};

/// Throws DeviceError when one slice with its halo does not fit.
std::vector<ZSlab> z_slabs(const Context& ctx, std::size_t nx, std::size_t ny, std::size_t nz, std::size_t halo,
                           std::size_t input_bytes_per_voxel, std::size_t output_bytes_per_voxel);

/// The most input and output slices of any slab: what buffers reused across them must hold.
struct SlabExtent {
    std::size_t input_slices = 0, output_slices = 0;
};
SlabExtent largest_slab(std::span<const ZSlab> slabs);

/// How slab work names itself: `stage` is reported once per slab (the fraction of slices before
/// it) and with 1 at the end; `task` is named in Cancelled.
struct SlabStage {
    std::string_view stage, task;
};

/// Calls `work(slab)` for each slab in order, checking cancellation and reporting before each.
void for_each_slab(std::span<const ZSlab> slabs, const Progress& progress, SlabStage names, const std::function<void(const ZSlab&)>& work);

/// Runs a row kernel over `slabs`, one submission per slab, as for_each_slab. Per slab,
/// `prepare(slab, push)` uploads the slab's inputs, sets its push constants and returns its
/// rows (invocations; 0 skips the slab); the kernel runs over them in workgroups of `group`,
/// with `push.run[1]` the first row of each dispatch (the slab kernels' convention); then
/// `collect(slab, rows)` reads back what the kernel wrote.
template <class Push, class Prepare, class Collect>
void run_slabs(const Context& ctx, const ComputePipeline& pipeline, vk::DescriptorSet set, std::uint32_t group, Push push,
               std::span<const ZSlab> slabs, const Progress& progress, SlabStage names, Prepare&& prepare, Collect&& collect) {
    for_each_slab(slabs, progress, names, [&](const ZSlab& slab) {
        const std::size_t rows = prepare(slab, push);
        if (rows == 0) return;
        ctx.submit_and_wait([&](vk::CommandBuffer cmd) {
            pipeline.dispatch_rows(cmd, set, rows, group, push, [](Push& q, std::uint32_t first) { q.run[1] = first; });
            barrier::compute_to_host(cmd);  // collect reads the outputs once the fence has signalled
        });
        collect(slab, rows);
    });
}

}  // namespace vistf::gpu
