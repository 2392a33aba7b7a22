#include "compute/cluster/som_online_host.hpp"

#include <algorithm>
#include <barrier>
#include <cmath>
#include <limits>
#include <thread>

#include "compute/cluster/som_online_body.hpp"

namespace vistf {

namespace {

constexpr int kLanes = 16;  // per-lane running minima: the search's compare-and-select vectorises

struct Nearest {
    float d;
    std::uint32_t i;
};
// Nearer, or as near with a lower index: a total order, so shares combine in any grouping.
bool nearer(Nearest a, Nearest b) { return a.d < b.d || (a.d == b.d && a.i < b.i); }

struct Step {
    const float* x;
    float eta, sigma;
};

// Weights as planes, feature k of neuron i at k * n + i.
std::vector<float> planes_of(const Som& som) {
    const std::size_t n = static_cast<std::size_t>(som.size) * som.size;
    std::vector<float> p(som.weights.size());
    for (std::size_t i = 0; i < n; ++i)
        for (int k = 0; k < som.dims; ++k) p[k * n + i] = som.weights[i * som.dims + k];
    return p;
}

void interleave(const std::vector<float>& p, Som& som) {
    const std::size_t n = static_cast<std::size_t>(som.size) * som.size;
    for (std::size_t i = 0; i < n; ++i)
        for (int k = 0; k < som.dims; ++k) som.weights[i * som.dims + k] = p[k * n + i];
}

// One band's share of a step's update: w += eta h (x - w) where h = k(dr) k(dc) >= 1e-6.
void update_band(float* planes, std::size_t n, int m, int dims, const Step& st, std::uint32_t bmu, int row0, int row1, float reach_factor,
                 std::vector<float>& kernel, std::vector<float>& column_kernel) {
    const int reach = std::min(m - 1, static_cast<int>(std::ceil(st.sigma * reach_factor)));
    const float two_s2 = 2.0f * st.sigma * st.sigma;
    for (int d = 0; d <= reach; ++d) kernel[d] = kernel_exp(-static_cast<float>(d * d) / two_s2);
    const int br = static_cast<int>(bmu / m), bc = static_cast<int>(bmu % m);
    const int r0 = std::max(row0, br - reach), r1 = std::min(row1 - 1, br + reach);
    const int c0 = std::max(0, bc - reach), c1 = std::min(m - 1, bc + reach);
    for (int c = c0; c <= c1; ++c) column_kernel[c] = kernel[std::abs(c - bc)];
    for (int r = r0; r <= r1; ++r) {
        const float kr = kernel[std::abs(r - br)];
        for (int k = 0; k < dims; ++k) {
            float* w = planes + k * n + static_cast<std::size_t>(r) * m;
            const float xk = st.x[k];
            for (int c = c0; c <= c1; ++c) {
                const float h = kr * column_kernel[c];
                const float moved = w[c] + (st.eta * h) * (xk - w[c]);
                w[c] = h < kOnlineNegligible ? w[c] : moved;  // select, not branch: it vectorises
            }
        }
    }
}

// One band's nearest neuron to x.
Nearest search_band(const float* planes, std::size_t n, int m, int dims, const float* x, int row0, int row1, std::vector<float>& dist) {
    float best_d[kLanes];
    std::uint32_t best_i[kLanes];
    std::fill(best_d, best_d + kLanes, std::numeric_limits<float>::max());
    std::fill(best_i, best_i + kLanes, kNoNeuron);
    Nearest tail{std::numeric_limits<float>::max(), kNoNeuron};
    for (int r = row0; r < row1; ++r) {
        std::fill(dist.begin(), dist.end(), 0.0f);
        for (int k = 0; k < dims; ++k) {
            const float* w = planes + k * n + static_cast<std::size_t>(r) * m;
            const float xk = x[k];
            for (int c = 0; c < m; ++c) {
                const float e = xk - w[c];
                dist[c] += e * e;
            }
        }
        const std::uint32_t base = static_cast<std::uint32_t>(r) * static_cast<std::uint32_t>(m);
        int c = 0;
        for (; c + kLanes <= m; c += kLanes)
            for (int l = 0; l < kLanes; ++l) {
                const bool closer = dist[c + l] < best_d[l];  // strictly: each lane keeps its lowest index
                best_d[l] = closer ? dist[c + l] : best_d[l];
                best_i[l] = closer ? base + static_cast<std::uint32_t>(c + l) : best_i[l];
            }
        for (; c < m; ++c)
            if (nearer({dist[c], base + static_cast<std::uint32_t>(c)}, tail)) tail = {dist[c], base + static_cast<std::uint32_t>(c)};
    }
    Nearest best = tail;
    for (int l = 0; l < kLanes; ++l)
        if (nearer({best_d[l], best_i[l]}, best)) best = {best_d[l], best_i[l]};
    return best;
}

}  // namespace

void som_online_host(Som& som, const std::vector<float>& samples, const OnlineSteps& steps, std::vector<std::uint32_t>* bmus, unsigned workers) {
    const int m = som.size, dims = som.dims;
    const std::size_t n = static_cast<std::size_t>(m) * m, count = steps.sample.size();
    workers = std::max(1u, std::min<unsigned>(workers, static_cast<unsigned>(m)));
    std::vector<float> planes = planes_of(som);
    const float reach_factor = som_online_reach_factor();
    auto step = [&](std::size_t s) { return Step{samples.data() + static_cast<std::size_t>(steps.sample[s]) * dims, steps.eta[s], steps.sigma[s]}; };
    if (bmus) bmus->assign(count, 0);
    // Shares are double-buffered: a worker writes step s + 2's only after every worker has
    // passed step s + 1's barrier, that is, after each has read step s's. One barrier a step.
    std::vector<Nearest> shares(2 * static_cast<std::size_t>(workers));
    std::barrier sync(static_cast<std::ptrdiff_t>(workers));
    // Each worker's scratch, made here so that no allocation can fail inside a thread.
    std::vector<std::vector<float>> scratch(3 * static_cast<std::size_t>(workers), std::vector<float>(static_cast<std::size_t>(m)));
    auto work = [&](unsigned w) {
        std::vector<float>& kernel = scratch[3 * w];
        std::vector<float>& column_kernel = scratch[3 * w + 1];
        std::vector<float>& dist = scratch[3 * w + 2];
        const int row0 = static_cast<int>(static_cast<std::size_t>(m) * w / workers), row1 = static_cast<int>(static_cast<std::size_t>(m) * (w + 1) / workers);
        std::uint32_t last_bmu = 0;
        for (std::size_t s = 0; s <= count; ++s) {
            // No BMU (every distance NaN): nothing moves, as in the serial loop's empty box.
            if (s > 0 && last_bmu != kNoNeuron) update_band(planes.data(), n, m, dims, step(s - 1), last_bmu, row0, row1, reach_factor, kernel, column_kernel);
            if (s == count) break;
            Nearest* share = shares.data() + (s % 2) * workers;
            share[w] = search_band(planes.data(), n, m, dims, step(s).x, row0, row1, dist);
            sync.arrive_and_wait();
            Nearest best = share[0];
            for (unsigned v = 1; v < workers; ++v)
                if (nearer(share[v], best)) best = share[v];
            last_bmu = best.i;
            if (w == 0 && bmus) (*bmus)[s] = best.i;
        }
    };
    std::vector<std::thread> threads;
    for (unsigned w = 1; w < workers; ++w) threads.emplace_back(work, w);
    work(0);
    for (auto& t : threads) t.join();
    interleave(planes, som);
}

}  // namespace vistf
