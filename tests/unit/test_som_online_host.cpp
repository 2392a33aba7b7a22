// som_online_host (the fast host path of the online SOM) against the rule written out one
// neuron at a time: the same weights to the bit and the same BMUs, for 1, 2 and 3 workers (bands
// of rows that do not divide the map), map sides that are not a multiple of the vector width,
// values made to tie, and neighbourhoods from the whole map down to one neuron.
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "compute/cluster/som_online.hpp"
#include "compute/cluster/som_online_host.hpp"

using namespace vistf;

namespace {

// The thesis's step, literally: the nearest neuron (strictly nearer wins, so the lowest index),
// then w += eta h (x - w) wherever h = k(dr) k(dc) is not negligible.
void literal_steps(Som& som, const std::vector<float>& samples, const OnlineSteps& steps, std::vector<std::uint32_t>& bmus) {
    const int m = som.size, dims = som.dims;
    const float reach_factor = som_online_reach_factor();
    bmus.clear();
    for (std::size_t s = 0; s < steps.sample.size(); ++s) {
        const float* x = samples.data() + std::size_t{steps.sample[s]} * dims;
        float best = std::numeric_limits<float>::max();
        std::uint32_t bmu = 0;
        for (int i = 0; i < m * m; ++i) {
            float d = 0;
            for (int k = 0; k < dims; ++k) {
                const float e = x[k] - som.weights[std::size_t(i) * dims + k];
                d += e * e;
            }
            if (d < best) {
                best = d;
                bmu = static_cast<std::uint32_t>(i);
            }
        }
        bmus.push_back(bmu);
        const float sigma = steps.sigma[s], two_s2 = 2.0f * sigma * sigma;
        const int reach = std::min(m - 1, static_cast<int>(std::ceil(sigma * reach_factor)));
        const int br = static_cast<int>(bmu) / m, bc = static_cast<int>(bmu) % m;
        for (int r = std::max(0, br - reach); r <= std::min(m - 1, br + reach); ++r)
            for (int c = std::max(0, bc - reach); c <= std::min(m - 1, bc + reach); ++c) {
                const float h = kernel_exp(-static_cast<float>((r - br) * (r - br)) / two_s2) * kernel_exp(-static_cast<float>((c - bc) * (c - bc)) / two_s2);
                if (h < 1e-6f) continue;
                const float g = steps.eta[s] * h;
                float* w = som.weights.data() + (std::size_t(r) * m + c) * dims;
                for (int k = 0; k < dims; ++k) w[k] = w[k] + g * (x[k] - w[k]);
            }
    }
}

struct Case {
    int side, dims, steps;
    float sigma0;
    bool ties;  // values on a grid of quarters: many equal distances
};

void expect_same_as_literal(const Case& c, unsigned workers) {
    std::mt19937 rng(static_cast<unsigned>(c.side * 131 + c.steps));
    std::uniform_real_distribution<float> u(0, 1);
    auto value = [&] { return c.ties ? std::floor(u(rng) * 4) / 4 : u(rng); };
    Som som;
    som.size = c.side;
    som.dims = c.dims;
    som.weights.resize(std::size_t(c.side) * c.side * c.dims);
    for (auto& w : som.weights) w = value();
    std::vector<float> samples(200 * std::size_t(c.dims));
    for (auto& v : samples) v = value();
    OnlineSteps steps;
    for (int t = 0; t < c.steps; ++t) {
        steps.sample.push_back(static_cast<std::uint32_t>(rng() % 200));
        steps.eta.push_back(0.5f * std::exp(-static_cast<float>(t) / c.steps));
        steps.sigma.push_back(c.sigma0 * std::exp(-4.0f * t / c.steps) + 0.3f);  // to below one cell
    }
    Som literal = som, fast = som;
    std::vector<std::uint32_t> literal_bmus, fast_bmus;
    literal_steps(literal, samples, steps, literal_bmus);
    som_online_host(fast, samples, steps, &fast_bmus, workers);
    EXPECT_EQ(fast_bmus, literal_bmus) << "side " << c.side << ", workers " << workers;
    std::size_t differ = 0;
    for (std::size_t i = 0; i < literal.weights.size(); ++i) differ += std::memcmp(&literal.weights[i], &fast.weights[i], 4) != 0;
    EXPECT_EQ(differ, 0u) << "weights differing in their bits; side " << c.side << ", workers " << workers;
}

}  // namespace

TEST(SomOnlineHost, EqualsTheLiteralRuleToTheBit) {
    for (const Case& c : {Case{37, 7, 400, 30, false}, Case{37, 7, 400, 30, true}, Case{16, 3, 300, 12, true}, Case{5, 2, 100, 4, false},
                          Case{64, 8, 200, 90, false}})
        for (const unsigned workers : {1u, 2u, 3u}) expect_same_as_literal(c, workers);
}
