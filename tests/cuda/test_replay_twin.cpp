// The CUDA visibility replay's per-ray body (replay_body.hpp), run on the CPU as its grid
// (grid_twins.hpp), against the host replay (host_replay.cpp, itself equal to
// visibility_replay.comp): the 2^-24 fixed-point sums bit for bit. The runs are synthetic,
// laid out as visibility_runs.comp leaves them: linked 16-word blocks handed out in the
// order rays ask for them, so each ray's blocks are scattered.
#include <algorithm>
#include <random>

#include <gtest/gtest.h>

#include "compute/visibility/host_replay.hpp"
#include "tests/cuda/grid_twins.hpp"

using namespace vistf;

namespace {

struct Recorded {
    std::vector<std::uint32_t> heads, blocks;
};

// Ray r's runs (bin << 16 | length) into linked blocks, the blocks of all rays interleaved.
Recorded record(const std::vector<std::vector<std::uint32_t>>& rays, std::mt19937& rng) {
    Recorded out;
    out.heads.assign(rays.size(), kNoBlock);
    std::vector<std::uint32_t> last(rays.size(), kNoBlock);  // each ray's current block
    std::vector<std::size_t> written(rays.size(), 0);
    std::vector<std::size_t> pending;
    for (std::size_t r = 0; r < rays.size(); ++r)
        if (!rays[r].empty()) pending.push_back(r);
    while (!pending.empty()) {  // a random ray asks for its next block
        const std::size_t pick = rng() % pending.size(), r = pending[pick];
        const auto block = static_cast<std::uint32_t>(out.blocks.size() / 16);
        out.blocks.resize(out.blocks.size() + 16, 0);
        (last[r] == kNoBlock ? out.heads[r] : out.blocks[std::size_t{last[r]} * 16 + 15]) = block;
        last[r] = block;
        const std::size_t n = std::min<std::size_t>(kRunsPerBlock, rays[r].size() - written[r]);
        std::copy_n(rays[r].begin() + static_cast<std::ptrdiff_t>(written[r]), n, out.blocks.begin() + std::ptrdiff_t{block} * 16);
        written[r] += n;
        if (written[r] == rays[r].size()) {
            out.blocks[std::size_t{block} * 16 + 15] = kNoBlock;  // a full last block ends the chain here
            pending.erase(pending.begin() + static_cast<std::ptrdiff_t>(pick));
        }
    }
    return out;
}

}  // namespace

TEST(CudaTwinReplay, EqualsTheHostReplayBitForBit) {
    std::mt19937 rng(17);
    const std::uint32_t views = 3, rays_per_view = 40, bins = 65;  // the last bin: no data (opacity 0)
    std::vector<float> opacity(bins, 0.0f);
    for (std::uint32_t b = 0; b + 1 < bins; ++b) opacity[b] = b % 9 == 0 ? 0.0f : b % 13 == 0 ? 1.0f : std::uniform_real_distribution<float>(0, 0.05f)(rng);
    std::vector<std::vector<std::uint32_t>> rays(views * rays_per_view);
    for (auto& runs : rays) {
        const std::size_t n = rng() % 50;  // 0 runs, fewer than a block, exactly 15 or 30, several blocks
        for (std::size_t k = 0; k < n; ++k) runs.push_back(static_cast<std::uint32_t>(rng() % bins) << 16 | (1 + rng() % 300));
    }
    rays[1].resize(15);
    rays[2].resize(30);
    const Recorded rec = record(rays, rng);
    std::vector<RenderParams> params(views);
    const std::vector<float> termination = {1.0f, 0.95f, 0.5f};  // none, late, early
    for (std::uint32_t v = 0; v < views; ++v) params[v].termination_opacity = termination[v];

    const std::vector<std::uint64_t> host =
        replay_runs_on_host({flatten_runs(0, views, rec.heads, rec.blocks)}, params, rays_per_view, opacity);
    const std::vector<std::uint64_t> twin = test::replay_grid(rec.heads, rec.blocks, opacity, termination, rays_per_view);
    ASSERT_EQ(twin.size(), host.size());
    std::size_t wrong = 0, first_wrong = 0, nonzero = 0;
    for (std::size_t b = 0; b < bins; ++b) {
        nonzero += host[b] != 0;
        if (twin[b] != host[b] && wrong++ == 0) first_wrong = b;
    }
    EXPECT_EQ(wrong, 0u) << wrong << " of " << bins << " bins differ; the first, bin " << first_wrong << ": twin " << twin[first_wrong] << ", host "
                         << host[first_wrong];
    EXPECT_GT(nonzero, bins / 2) << "the runs reach most bins";
}
