#include "compute/visibility/host_replay.hpp"

#include <omp.h>

#include "compute/visibility/replay_body.hpp"
#include "compute/visibility/visibility_bins.hpp"

namespace vistf {

namespace {

// One ray's runs into `sums`, as visibility_replay.comp's main() does for one invocation.
void replay_ray(const std::uint32_t* run, const std::uint32_t* end, float early_termination, const float* opacity, std::uint64_t* sums) {
    float acc = 0.0f;
    for (; run != end; ++run) {
        const std::uint32_t bin = *run >> 16;
        std::uint64_t e = 0;
        const bool done = replay_run(opacity[bin], *run & 0xffffu, early_termination, acc, e);
        sums[bin] += e;
        if (done) return;
    }
}

}  // namespace

HostRuns flatten_runs(std::uint32_t first_view, std::uint32_t views, std::span<const std::uint32_t> heads, std::span<const std::uint32_t> blocks) {
    HostRuns h;
    h.first_view = first_view;
    h.views = views;
    h.start.reserve(heads.size() + 1);
    h.runs.reserve(blocks.size());
    for (std::uint32_t block : heads) {
        h.start.push_back(h.runs.size());
        for (std::uint32_t slot = 0; block != 0xffffffffu;) {
            if (slot == 15) {
                block = blocks[std::size_t{block} * 16 + 15];
                slot = 0;
                continue;
            }
            const std::uint32_t run = blocks[std::size_t{block} * 16 + slot++];
            if (run == 0) break;
            h.runs.push_back(run);
        }
    }
    h.start.push_back(h.runs.size());
    return h;
}

std::vector<std::uint64_t> replay_runs_on_host(const std::vector<HostRuns>& chunks, const std::vector<RenderParams>& views,
                                               std::uint32_t rays_per_view, const std::vector<float>& opacity) {
    const std::size_t bins = opacity.size();
    const int threads = omp_get_max_threads();
    std::vector<std::uint64_t> per_thread(static_cast<std::size_t>(threads) * bins, 0);
    for (const HostRuns& c : chunks) {
        const std::int64_t rays = static_cast<std::int64_t>(c.start.size()) - 1;
#pragma omp parallel for schedule(dynamic, 1024)
        for (std::int64_t ray = 0; ray < rays; ++ray) {
            const std::size_t r = static_cast<std::size_t>(ray), view = c.first_view + r / rays_per_view;
            replay_ray(c.runs.data() + c.start[r], c.runs.data() + c.start[r + 1], views[view].termination_opacity, opacity.data(),
                       per_thread.data() + static_cast<std::size_t>(omp_get_thread_num()) * bins);
        }
    }
    std::vector<std::uint64_t> sums(bins, 0);  // integer sums: the same in any order
    for (int t = 0; t < threads; ++t)
        for (std::size_t b = 0; b < bins; ++b) sums[b] += per_thread[static_cast<std::size_t>(t) * bins + b];
    return sums;
}

}  // namespace vistf
