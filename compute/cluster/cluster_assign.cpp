#include "compute/cluster/cluster_assign.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <shaders/spirv.hpp>

#include "engine/gpu/barriers.hpp"
#include "engine/gpu/buffer.hpp"
#include "engine/gpu/compute_pipeline.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/parallel.hpp"

namespace vistf {

ClusterCentres cluster_centres(const Som& som, const std::vector<std::uint32_t>& hits, const std::vector<int>& neuron_cluster, int k) {
    if (k < 1 || k > kMaxClusters) throw InvalidParameter("clusters", k, "1.." + std::to_string(kMaxClusters));
    ClusterCentres c;
    c.k = k;
    c.dims = som.dims;
    c.values.assign(static_cast<std::size_t>(k) * som.dims, 0.0f);
    c.weights.assign(static_cast<std::size_t>(k), 1.0f);
    std::vector<double> weighted(c.values.size(), 0.0), plain(c.values.size(), 0.0), hit_sum(k, 0.0), neurons(k, 0.0);
    for (std::size_t j = 0; j < neuron_cluster.size(); ++j) {
        const int i = neuron_cluster[j];
        if (i < 0 || i >= k) continue;
        const double h = hits[j];
        for (int d = 0; d < som.dims; ++d) {
            weighted[i * som.dims + d] += h * som.neuron(j)[d];
            plain[i * som.dims + d] += som.neuron(j)[d];
        }
        hit_sum[i] += h;
        neurons[i] += 1;
    }
    for (int i = 0; i < k; ++i)
        for (int d = 0; d < som.dims; ++d) {
            const std::size_t at = static_cast<std::size_t>(i) * som.dims + d;
            c.values[at] = static_cast<float>(hit_sum[i] > 0 ? weighted[at] / hit_sum[i] : neurons[i] > 0 ? plain[at] / neurons[i] : 0.0);
        }
    return c;
}

float assignment_score(const float* f, const ClusterCentres& c, int i) {
    float d2 = 0;
    for (int d = 0; d < c.dims; ++d) {
        const float e = f[d] - c.centre(i)[d];
        d2 += e * e;
    }
    return d2 / (c.weights[i] * c.weights[i]);
}

int refine_centres(const Som& som, const std::vector<std::uint32_t>& hits, std::vector<int>& neuron_cluster, ClusterCentres& c, int iterations) {
    const std::size_t neurons = hits.size();
    int done = 0;
    for (; done < iterations; ++done) {
        std::atomic<bool> changed{false};
        parallel_ranges(neurons, [&](std::size_t b, std::size_t e) {
            bool any = false;
            for (std::size_t j = b; j < e; ++j) {
                float best = std::numeric_limits<float>::infinity();
                int label = 0;
                for (int i = 0; i < c.k; ++i) {
                    const float s = assignment_score(som.neuron(j), c, i);
                    if (s < best) {
                        best = s;
                        label = i;
                    }
                }
                any |= neuron_cluster[j] != label;
                neuron_cluster[j] = label;
            }
            if (any) changed = true;
        });
        if (!changed) break;
        std::vector<double> sum(c.values.size(), 0.0), weight(static_cast<std::size_t>(c.k), 0.0);
        for (std::size_t j = 0; j < neurons; ++j) {
            if (hits[j] == 0) continue;
            const int i = neuron_cluster[j];
            for (int d = 0; d < c.dims; ++d) sum[static_cast<std::size_t>(i) * c.dims + d] += static_cast<double>(hits[j]) * som.neuron(j)[d];
            weight[i] += hits[j];
        }
        for (int i = 0; i < c.k; ++i)
            if (weight[i] > 0)  // a centre that lost all its neurons stays where it was
                for (int d = 0; d < c.dims; ++d) c.values[static_cast<std::size_t>(i) * c.dims + d] = static_cast<float>(sum[static_cast<std::size_t>(i) * c.dims + d] / weight[i]);
    }
    return done;
}

std::vector<std::uint32_t> assign_reference(const FeatureTable& features, const ClusterCentres& c) {
    std::vector<std::uint32_t> labels(features.rows);
    parallel_ranges(features.rows, [&](std::size_t b, std::size_t e) {
        for (std::size_t r = b; r < e; ++r) {
            float best = std::numeric_limits<float>::infinity();
            std::uint32_t label = 0;
            for (int i = 0; i < c.k; ++i) {
                const float s = assignment_score(features.row(r), c, i);
                if (s < best) {
                    best = s;
                    label = static_cast<std::uint32_t>(i);
                }
            }
            labels[r] = label;
        }
    });
    return labels;
}

std::vector<std::uint32_t> assign_gpu(const gpu::Context& ctx, const FeatureTable& features, const ClusterCentres& c) {
    if (features.columns != c.dims || c.dims < 1 || c.dims > 8) throw std::invalid_argument("assign: feature columns differ from the centres'");
    if (c.k < 1 || c.k > kMaxClusters) throw InvalidParameter("clusters", c.k, "1.." + std::to_string(kMaxClusters));
    std::vector<std::uint32_t> labels(features.rows);
    if (features.rows == 0) return labels;
    constexpr std::uint32_t group = 64;
    gpu::ComputePipeline pipeline(ctx, {.spirv = spirv::cluster_assign,
                                        .bindings = {vk::DescriptorType::eStorageBuffer, vk::DescriptorType::eStorageBuffer, vk::DescriptorType::eStorageBuffer},
                                        .push_constant_bytes = 12,
                                        .specialization = {group, 1, 1, static_cast<std::uint32_t>(c.dims)},
                                        .max_sets = 1});
    // Rows in chunks within the storage-buffer range (input and output each).
    const std::size_t row_bytes = 4 * static_cast<std::size_t>(c.dims);
    const std::uint64_t limit = std::min<std::uint64_t>(ctx.limits().maxStorageBufferRange, ctx.max_allocation());
    const std::size_t chunk = std::min<std::size_t>(features.rows, limit / row_bytes);
    gpu::Buffer in(ctx, chunk * row_bytes, vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);
    std::vector<float> table(c.values);
    for (const float w : c.weights) table.push_back(w * w);
    gpu::Buffer centres(ctx, table.size() * 4, vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);
    centres.upload(std::as_bytes(std::span(table)));
    gpu::Buffer out(ctx, chunk * 4, vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device);
    const gpu::Resource res[] = {gpu::Resource::storage_buffer(in), gpu::Resource::storage_buffer(centres), gpu::Resource::storage_buffer(out)};
    const vk::DescriptorSet set = pipeline.make_set(res);
    const std::size_t per_dispatch = std::size_t{ctx.limits().maxComputeWorkGroupCount[0]} * group;
    for (std::size_t begin = 0; begin < features.rows; begin += chunk) {
        const std::size_t n = std::min(chunk, features.rows - begin);
        in.upload(std::as_bytes(std::span(features.values.data() + begin * c.dims, n * c.dims)));
        ctx.submit_and_wait([&](vk::CommandBuffer cmd) {
            for (std::size_t b = 0; b < n; b += per_dispatch) {
                const std::uint32_t push[3] = {static_cast<std::uint32_t>(n), static_cast<std::uint32_t>(c.k), static_cast<std::uint32_t>(b)};
                pipeline.dispatch(cmd, set, {gpu::groups_for(std::min(n - b, per_dispatch), group), 1, 1}, push);
            }
            gpu::barrier::compute_to_host(cmd);
        });
        out.download(std::as_writable_bytes(std::span(labels.data() + begin, n)));
    }
    return labels;
}

std::size_t edit_cluster_weight(const FeatureTable& features, std::vector<std::uint32_t>& labels, ClusterCentres& centres, int target,
                                float weight, const std::vector<int>& selected) {
    if (target < 0 || target >= centres.k) throw InvalidParameter("weight", target + 1, "clusters 1.." + std::to_string(centres.k));
    if (!(weight > 0) || !std::isfinite(weight)) throw InvalidParameter("weight", weight, "positive finite numbers");
    for (const int s : selected)
        if (s < 0 || s >= centres.k) throw InvalidParameter("with", s + 1, "clusters 1.." + std::to_string(centres.k));
    const float before = centres.weights[target];
    centres.weights[target] = weight;
    std::vector<int> group(selected);
    group.push_back(target);
    std::sort(group.begin(), group.end());
    group.erase(std::unique(group.begin(), group.end()), group.end());
    std::vector<char> in_selected(static_cast<std::size_t>(centres.k), 0);
    for (const int s : selected) in_selected[s] = 1;
    // The nearest of `candidates` by (score, index): the full reassignment's choice among them.
    auto nearest = [&](const float* f, const std::vector<int>& candidates) {
        int best = candidates.front();
        float best_score = assignment_score(f, centres, best);
        for (const int i : candidates) {
            const float s = assignment_score(f, centres, i);
            if (s < best_score || (s == best_score && i < best)) {
                best = i;
                best_score = s;
            }
        }
        return best;
    };
    std::size_t moved = 0;
    for (std::size_t r = 0; r < features.rows; ++r) {
        const int own = static_cast<int>(labels[r]);
        int now = own;
        if (weight > before && in_selected[own] && own != target) now = nearest(features.row(r), {own, target});
        else if (weight < before && own == target) now = nearest(features.row(r), group);
        if (now != own) {
            labels[r] = static_cast<std::uint32_t>(now);
            ++moved;
        }
    }
    return moved;
}

}  // namespace vistf
