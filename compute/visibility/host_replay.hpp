#pragma once
// The replay of recorded bin runs (shaders/visibility_replay.comp) on the host's threads, for
// when the only device is a CPU driver: there the shader pays one atomic per run and lavapipe's
// dispatch, here each thread sums into its own table and the tables are added at the end.
// Same per-sample float arithmetic and 2^-24 fixed-point values, and integer sums commute, so
// the result equals the shader's bit for bit.
#include <cstdint>
#include <span>
#include <vector>

#include "engine/render/render_inputs.hpp"

namespace vistf {

/// The runs of consecutive views [first_view, first_view + views), each ray's in order and
/// rays one after another (ray r's are runs[start[r]] .. runs[start[r + 1]]), each run
/// bin << 16 | length: a stream the replay reads front to back.
struct HostRuns {
    std::uint32_t first_view = 0, views = 0;
    std::vector<std::uint64_t> start;
    std::vector<std::uint32_t> runs;
};

/// `heads` and `blocks` as visibility_runs.comp leaves them (the first block of each ray,
/// 0xffffffff for none; linked blocks of 16 words: 15 runs, 0 ending a partly filled block,
/// then the next block), laid out as HostRuns. The GPU pool hands blocks out in the order
/// invocations ask, so a ray's blocks are scattered; reading them in place costs a cache
/// miss a run.
HostRuns flatten_runs(std::uint32_t first_view, std::uint32_t views, std::span<const std::uint32_t> heads, std::span<const std::uint32_t> blocks);

/// e per bin (2^-24 fixed point) over every ray of `chunks`, for the step-corrected opacity
/// of each bin (`opacity`, the no-data bin included); `views` gives each ray's early
/// termination. Deterministic.
std::vector<std::uint64_t> replay_runs_on_host(const std::vector<HostRuns>& chunks, const std::vector<RenderParams>& views,
                                               std::uint32_t rays_per_view, const std::vector<float>& opacity);

}  // namespace vistf
