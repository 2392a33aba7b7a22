#pragma once
// The CUDA kernels' per-thread bodies run on the CPU as their launch wrappers lay them out on
// the GPU (compute/**/*_cuda.cu): a loop over the grid's threads per phase, the phases in the
// kernels' order. What a test compares with the C++ references is then the kernels' own
// arithmetic and indexing, without a GPU.
#include <cstdint>
#include <vector>

#include "compute/cluster/som.hpp"
#include "compute/cluster/som_bmu_body.hpp"
#include "compute/cluster/som_online.hpp"
#include "compute/cluster/som_online_body.hpp"
#include "compute/visibility/replay_body.hpp"

namespace vistf::test {

/// bmu_kernel: thread s searches for sample s.
inline BmuResult bmu_grid(const Som& som, const std::vector<float>& samples, std::size_t count) {
    BmuResult r;
    const auto neurons = static_cast<std::uint32_t>(som.size * som.size);
    for (std::uint32_t s = 0; s < count; ++s) {
        const BmuPair b = som_bmu_body(samples.data(), som.weights.data(), neurons, som.dims, s);
        r.first.push_back(b.first);
        r.second.push_back(b.second);
        r.distance2.push_back(b.best);
    }
    return r;
}

/// online_kernel with `blocks` x `block` threads (block a power of two): per step, every
/// thread's share of the search, each block's tree reduction, the blocks' shares combined,
/// the kernel table, the box's neurons strided over the threads.
inline void online_grid(Som& som, const std::vector<float>& samples, const OnlineSteps& steps, unsigned blocks, unsigned block,
                        std::vector<std::uint32_t>* bmus = nullptr) {
    const int m = som.size, dims = som.dims;
    const auto n = static_cast<std::uint32_t>(m * m), threads = blocks * block;
    std::vector<NeuronDistance> share(threads), partial(blocks);
    std::vector<float> kernel(static_cast<std::size_t>(m));
    for (std::size_t s = 0; s < steps.sample.size(); ++s) {
        const float* x = samples.data() + static_cast<std::size_t>(steps.sample[s]) * dims;
        for (std::uint32_t tid = 0; tid < threads; ++tid) share[tid] = som_online_search(x, som.weights.data(), n, dims, tid, threads);
        for (unsigned b = 0; b < blocks; ++b) {
            NeuronDistance* best = share.data() + b * block;
            for (unsigned stride = block / 2; stride > 0; stride >>= 1)
                for (unsigned t = 0; t < stride; ++t)
                    if (som_online_better(best[t + stride], best[t])) best[t] = best[t + stride];
            partial[b] = best[0];
        }
        NeuronDistance bmu = partial[0];
        for (unsigned b = 1; b < blocks; ++b)
            if (som_online_better(partial[b], bmu)) bmu = partial[b];
        const int reach = som_online_reach(steps.sigma[s], som_online_reach_factor(), m);
        for (int d = 0; d <= reach; ++d) kernel[d] = som_online_kernel(d, steps.sigma[s]);
        const SomBox box = som_online_box(bmu.i, reach, m);
        for (std::uint32_t tid = 0; tid < threads; ++tid)
            for (std::uint32_t q = tid; q < static_cast<std::uint32_t>(box.size()); q += threads)
                som_online_update(som.weights.data(), x, kernel.data(), box, static_cast<int>(q), m, dims, steps.eta[s], kOnlineNegligible);
        if (bmus) bmus->push_back(bmu.i);
    }
}

/// replay_kernel: thread `ray` replays its ray, each run's sum added to its bin.
inline std::vector<std::uint64_t> replay_grid(const std::vector<std::uint32_t>& heads, const std::vector<std::uint32_t>& blocks, const std::vector<float>& opacity,
                                              const std::vector<float>& termination, std::uint32_t rays_per_view) {
    std::vector<std::uint64_t> sums(opacity.size(), 0);
    for (std::uint32_t ray = 0; ray < heads.size(); ++ray)
        replay_ray_body(heads.data(), blocks.data(), opacity.data(), ray, termination[ray / rays_per_view],
                        [&](std::uint32_t bin, std::uint64_t e) { sums[bin] += e; });
    return sums;
}

}  // namespace vistf::test
