#include "compute/cluster/som.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <shaders/spirv.hpp>

#include <Eigen/Dense>

#include "compute/cluster/som_online.hpp"
#include "engine/gpu/barriers.hpp"
#include "engine/gpu/buffer.hpp"
#include "engine/gpu/compute_pipeline.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/parallel.hpp"
#if VISTF_HAS_CUDA
#include "compute/cluster/som_cuda.hpp"
#include "engine/gpu/cuda_device.hpp"
#endif

namespace vistf {

namespace {

constexpr float kNegligible = 1e-6f;  // neighbourhood weights below this are not applied

double sigma0(int m) { return std::sqrt(2.0) * m; }
// sigma(t) = sigma0 exp(-t / tau), tau = T / log(sigma0): sigma(T) = 1.
double sigma_at(double t, int m, int epochs) {
    const double s0 = sigma0(m);
    if (s0 <= 1) return s0;
    return s0 * std::exp(-t * std::log(s0) / epochs);
}

float squared_distance(const float* x, const float* w, int dims) {
    float d = 0;
    for (int c = 0; c < dims; ++c) {
        const float e = x[c] - w[c];
        d += e * e;
    }
    return d;
}

// Gaussian weights exp(-d^2 / (2 sigma^2)) for d = 0..reach, reach where they fall below kNegligible.
std::vector<double> gaussian_kernel(double sigma, int m) {
    const int reach = std::min(m - 1, static_cast<int>(std::ceil(sigma * std::sqrt(-2.0 * std::log(kNegligible)))));
    std::vector<double> k(static_cast<std::size_t>(reach) + 1);
    for (int d = 0; d <= reach; ++d) k[d] = std::exp(-0.5 * d * d / (sigma * sigma));
    return k;
}

// out[row][col] = sum over |c - col| <= reach of k[|c - col|] in[row][c], for `channels`
// interleaved values per grid point; transpose = true runs along columns instead.
void smooth_axis(const std::vector<double>& in, std::vector<double>& out, int m, int channels, const std::vector<double>& k, bool along_rows) {
    const int reach = static_cast<int>(k.size()) - 1;
    parallel_ranges(static_cast<std::size_t>(m), [&](std::size_t b, std::size_t e) {
        for (std::size_t line = b; line < e; ++line)
            for (int p = 0; p < m; ++p) {
                double* o = &out[(along_rows ? line * m + p : p * static_cast<std::size_t>(m) + line) * channels];
                std::fill(o, o + channels, 0.0);
                for (int q = std::max(0, p - reach); q <= std::min(m - 1, p + reach); ++q) {
                    const double w = k[static_cast<std::size_t>(std::abs(q - p))];
                    const double* s = &in[(along_rows ? line * m + q : q * static_cast<std::size_t>(m) + line) * channels];
                    for (int c = 0; c < channels; ++c) o[c] += w * s[c];
                }
            }
    });
}

void batch_update(Som& som, const std::vector<float>& samples, std::size_t count, const std::vector<std::uint32_t>& bmu, double sigma) {
    const int m = som.size, dims = som.dims, ch = dims + 1;
    const std::size_t neurons = static_cast<std::size_t>(m) * m;
    std::vector<double> acc(neurons * ch, 0.0), tmp(neurons * ch);
    for (std::size_t j = 0; j < count; ++j) {
        double* a = &acc[bmu[j] * ch];
        for (int c = 0; c < dims; ++c) a[c] += samples[j * dims + c];
        a[dims] += 1;
    }
    const auto k = gaussian_kernel(sigma, m);
    smooth_axis(acc, tmp, m, ch, k, true);
    smooth_axis(tmp, acc, m, ch, k, false);
    for (std::size_t i = 0; i < neurons; ++i) {
        const double den = acc[i * ch + dims];
        if (den < 1e-12) continue;  // no sample within reach: keep the weights
        for (int c = 0; c < dims; ++c) som.weights[i * dims + c] = static_cast<float>(acc[i * ch + c] / den);
    }
}

bool grid_neighbours(std::uint32_t a, std::uint32_t b, int m) {
    const int ar = static_cast<int>(a) / m, ac = static_cast<int>(a) % m, br = static_cast<int>(b) / m, bc = static_cast<int>(b) % m;
    return a != b && std::abs(ar - br) <= 1 && std::abs(ac - bc) <= 1;
}

}  // namespace

void validate(const SomParams& p) {
    if (p.size < 2 || p.size > 1024) throw InvalidParameter("som", p.size, "2..1024");
    if (p.epochs < 1 || p.epochs > 1000) throw InvalidParameter("epochs", p.epochs, "1..1000");
    if (!(p.eta0 > 0 && p.eta0 <= 1)) throw InvalidParameter("eta0", p.eta0, "(0, 1]");
}

BmuResult som_bmu_reference(const Som& som, const std::vector<float>& samples, std::size_t count) {
    BmuResult r;
    r.first.resize(count);
    r.second.resize(count);
    r.distance2.resize(count);
    const std::size_t n = static_cast<std::size_t>(som.size) * som.size;
    parallel_ranges(count, [&](std::size_t b, std::size_t e) {
        for (std::size_t s = b; s < e; ++s) {
            const float* x = samples.data() + s * som.dims;
            float best = std::numeric_limits<float>::infinity(), next = best;
            std::uint32_t first = 0, second = 0;
            for (std::size_t i = 0; i < n; ++i) {
                const float d = squared_distance(x, som.neuron(i), som.dims);
                if (d < best) {
                    next = best;
                    second = first;
                    best = d;
                    first = static_cast<std::uint32_t>(i);
                } else if (d < next) {
                    next = d;
                    second = static_cast<std::uint32_t>(i);
                }
            }
            r.first[s] = first;
            r.second[s] = second;
            r.distance2[s] = best;
        }
    });
    return r;
}

BmuResult som_bmu_cuda(const Som& som, const std::vector<float>& samples, std::size_t count) {
    if (samples.size() < count * static_cast<std::size_t>(som.dims)) throw std::invalid_argument("som bmu: fewer samples than count");
#if VISTF_HAS_CUDA
    std::vector<BmuPair> pairs(count);
    cuda::som_bmu(samples.data(), count, som.weights.data(), static_cast<std::uint32_t>(som.size) * static_cast<std::uint32_t>(som.size), som.dims, pairs.data());
    BmuResult r;
    r.first.resize(count);
    r.second.resize(count);
    r.distance2.resize(count);
    for (std::size_t s = 0; s < count; ++s) {
        r.first[s] = pairs[s].first;
        r.second[s] = pairs[s].second;
        r.distance2[s] = pairs[s].best;
    }
    return r;
#else
    throw DeviceError("SOM BMU search on CUDA: " + cuda_unavailable_reason());
#endif
}

struct GpuBmuSearch::State {
    const gpu::Context& ctx;
    int neurons, dims, side, patches_per_side;
    std::size_t count = 0;
    std::vector<float> samples_host;          // as given
    std::vector<std::uint32_t> order;         // sample uploaded at place j: order[j]
    gpu::ComputePipeline pipeline;
    std::vector<std::uint32_t> previous;      // each sample's last BMU (empty before the first search)
    gpu::Buffer samples, weights, patches, result, groups, hints;
    vk::DescriptorSet set;
    static constexpr std::uint32_t group = 64, block = 8, patch_group = 4;
    State(const gpu::Context& c, int n, int d, std::size_t max_samples)
        : ctx(c), neurons(n), dims(d), side(static_cast<int>(std::lround(std::sqrt(static_cast<double>(n))))),
          patches_per_side(static_cast<int>(gpu::groups_for(static_cast<std::uint64_t>(side), block))),
          pipeline(c, {.spirv = spirv::som_bmu,
                       .bindings = std::vector<vk::DescriptorType>(6, vk::DescriptorType::eStorageBuffer),
                       .push_constant_bytes = 12,
                       .specialization = {group, 1, 1, static_cast<std::uint32_t>(d), block, patch_group},
                       .max_sets = 1}),
          samples(c, std::max<std::size_t>(4, max_samples * d * 4), vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device),
          weights(c, static_cast<std::size_t>(n) * d * 4, vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device),
          patches(c, static_cast<std::size_t>(patches_per_side) * patches_per_side * (d + 1) * 4, vk::BufferUsageFlagBits::eStorageBuffer,
                  gpu::MemoryUse::device),
          result(c, std::max<std::size_t>(16, max_samples * 16), vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device),
          groups(c, gpu::groups_for(static_cast<std::uint64_t>(side), block * patch_group) * gpu::groups_for(static_cast<std::uint64_t>(side), block * patch_group) * (d + 1) * 4,
                 vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device),
          hints(c, std::max<std::size_t>(4, max_samples * 4), vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device) {
        const gpu::Resource res[] = {gpu::Resource::storage_buffer(samples), gpu::Resource::storage_buffer(weights), gpu::Resource::storage_buffer(patches),
                                     gpu::Resource::storage_buffer(result),  gpu::Resource::storage_buffer(groups),  gpu::Resource::storage_buffer(hints)};
        set = pipeline.make_set(res);
    }
    void upload_samples() {
        std::vector<float> ordered(count * dims);
        std::vector<std::uint32_t> hint(count, ~0u);
        for (std::size_t j = 0; j < count; ++j) {
            std::copy_n(samples_host.data() + order[j] * dims, dims, ordered.data() + j * dims);
            if (!previous.empty()) hint[j] = previous[order[j]];
        }
        samples.upload(std::as_bytes(std::span(ordered)));
        hints.upload(std::as_bytes(std::span(hint)));
    }
    // Per square region of `size` x `size` neurons, row by row: the centroid and the radius,
    // widened so that rounding in the shader's distances can never prune a nearer neuron.
    std::vector<float> region_table(const Som& som, int size) const {
        std::vector<float> t;
        const int per_side = static_cast<int>(gpu::groups_for(static_cast<std::uint64_t>(side), static_cast<std::uint32_t>(size)));
        for (int pr = 0; pr < per_side; ++pr)
            for (int pc = 0; pc < per_side; ++pc) {
                const int r0 = pr * size, r1 = std::min(side, r0 + size), c0 = pc * size, c1 = std::min(side, c0 + size);
                auto w = [&](int r, int q) { return som.neuron(static_cast<std::size_t>(r) * side + q); };
                std::vector<double> c(dims, 0.0);
                for (int r = r0; r < r1; ++r)
                    for (int q = c0; q < c1; ++q)
                        for (int k = 0; k < dims; ++k) c[k] += w(r, q)[k];
                for (auto& v : c) v /= static_cast<double>((r1 - r0) * (c1 - c0));
                double radius = 0;
                for (int r = r0; r < r1; ++r)
                    for (int q = c0; q < c1; ++q) {
                        double d = 0;
                        for (int k = 0; k < dims; ++k) d += (w(r, q)[k] - c[k]) * (w(r, q)[k] - c[k]);
                        radius = std::max(radius, std::sqrt(d));
                    }
                for (const double v : c) t.push_back(static_cast<float>(v));
                t.push_back(static_cast<float>(radius * (1 + 1e-5) + 1e-5));
            }
        return t;
    }
};

GpuBmuSearch::GpuBmuSearch(const gpu::Context& ctx, int neurons, int dims, std::size_t max_samples) {
    if (dims < 1 || dims > 8) throw std::invalid_argument("som bmu: 1..8 feature columns");
    const std::uint64_t groups = gpu::groups_for(max_samples, State::group);
    if (groups > ctx.limits().maxComputeWorkGroupCount[0])
        throw DeviceError(ctx.device_name() + ": " + std::to_string(max_samples) + " SOM samples exceed one dispatch; use a smaller --sample");
    s_ = std::make_unique<State>(ctx, neurons, dims, max_samples);
    if (static_cast<std::size_t>(s_->side) * s_->side != static_cast<std::size_t>(neurons)) throw std::invalid_argument("som bmu: the map must be square");
}
GpuBmuSearch::~GpuBmuSearch() = default;

void GpuBmuSearch::set_samples(const std::vector<float>& samples, std::size_t count) {
    if (count * s_->dims * 4 > s_->samples.size()) throw std::invalid_argument("som bmu: more samples than reserved");
    s_->count = count;
    s_->samples_host.assign(samples.begin(), samples.begin() + static_cast<std::ptrdiff_t>(count * s_->dims));
    s_->order.resize(count);
    for (std::size_t j = 0; j < count; ++j) s_->order[j] = static_cast<std::uint32_t>(j);
    s_->previous.clear();
    if (count) s_->upload_samples();
}

BmuResult GpuBmuSearch::run(const Som& som) {
    if (som.dims != s_->dims || static_cast<std::size_t>(som.size) * som.size != static_cast<std::size_t>(s_->neurons))
        throw std::invalid_argument("som bmu: map does not match the search");
    BmuResult r;
    if (s_->count == 0) return r;
    s_->weights.upload(std::as_bytes(std::span(som.weights)));
    const std::vector<float> patches = s_->region_table(som, State::block), groups = s_->region_table(som, State::block * State::patch_group);
    s_->patches.upload(std::as_bytes(std::span(patches)));
    s_->groups.upload(std::as_bytes(std::span(groups)));
    const std::uint32_t push[3] = {static_cast<std::uint32_t>(s_->count), static_cast<std::uint32_t>(s_->side), static_cast<std::uint32_t>(s_->patches_per_side)};
    s_->ctx.submit_and_wait([&](vk::CommandBuffer cmd) {
        s_->pipeline.dispatch(cmd, s_->set, {gpu::groups_for(s_->count, State::group), 1, 1}, push);
        gpu::barrier::compute_to_host(cmd);
    });
    const auto raw = s_->result.download_vector<std::uint32_t>(4 * s_->count);
    r.first.resize(s_->count);
    r.second.resize(s_->count);
    r.distance2.resize(s_->count);
    for (std::size_t j = 0; j < s_->count; ++j) {
        const std::size_t i = s_->order[j];
        r.first[i] = raw[4 * j];
        r.second[i] = raw[4 * j + 1];
        std::memcpy(&r.distance2[i], &raw[4 * j + 2], 4);
        r.patches_searched += raw[4 * j + 3];
    }
    // Next time, samples that share a BMU sit side by side (stable, so deterministic).
    std::stable_sort(s_->order.begin(), s_->order.end(), [&](std::uint32_t a, std::uint32_t b) { return r.first[a] < r.first[b]; });
    s_->previous = r.first;
    s_->upload_samples();
    return r;
}

Som initial_som(const std::vector<float>& samples, std::size_t count, int dims, const SomParams& p) {
    Som som;
    som.size = p.size;
    som.dims = dims;
    const std::size_t neurons = static_cast<std::size_t>(p.size) * p.size;
    som.weights.assign(neurons * dims, 0.0f);
    if (count == 0) return som;
    if (p.init == SomParams::Init::random) {
        std::mt19937_64 rng(p.seed);
        for (std::size_t i = 0; i < neurons; ++i) {
            const std::size_t j = rng() % count;
            std::copy_n(samples.data() + j * dims, dims, som.weights.data() + i * dims);
        }
        return som;
    }
    Eigen::VectorXd mean = Eigen::VectorXd::Zero(dims);
    for (std::size_t j = 0; j < count; ++j)
        for (int c = 0; c < dims; ++c) mean[c] += samples[j * dims + c];
    mean /= static_cast<double>(count);
    Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(dims, dims);
    for (std::size_t j = 0; j < count; ++j) {
        Eigen::VectorXd d(dims);
        for (int c = 0; c < dims; ++c) d[c] = samples[j * dims + c] - mean[c];
        cov.noalias() += d * d.transpose();
    }
    cov /= static_cast<double>(count);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);
    // Ascending eigenvalues: the last two columns are the principal axes. Signs fixed so that
    // each axis' largest component is positive (deterministic across Eigen versions).
    auto axis = [&](int k) -> Eigen::VectorXd {
        if (k >= dims) return Eigen::VectorXd::Zero(dims);
        Eigen::VectorXd v = eig.eigenvectors().col(dims - 1 - k) * std::sqrt(std::max(0.0, eig.eigenvalues()[dims - 1 - k]));
        Eigen::Index big = 0;
        v.cwiseAbs().maxCoeff(&big);
        return v[big] < 0 ? Eigen::VectorXd(-v) : v;
    };
    const Eigen::VectorXd a1 = axis(0), a2 = axis(1);
    for (int r = 0; r < p.size; ++r)
        for (int c = 0; c < p.size; ++c) {
            const double u = 2.0 * (2.0 * c / (p.size - 1) - 1), v = 2.0 * (2.0 * r / (p.size - 1) - 1);
            const Eigen::VectorXd w = mean + u * a1 + v * a2;
            for (int k = 0; k < dims; ++k) som.weights[(static_cast<std::size_t>(r) * p.size + c) * dims + k] = static_cast<float>(w[k]);
        }
    return som;
}

SomTraining train_som(const gpu::Context* ctx, const std::vector<float>& samples, std::size_t count, int dims, const SomParams& p,
                      const Progress& progress) {
    validate(p);
    if (count == 0) throw InvalidParameter("sample", 0, "at least one voxel");
    SomTraining t;
    t.samples = count;
    t.som = initial_som(samples, count, dims, p);
    const int neurons = p.size * p.size;
    const bool cuda = p.backend == Backend::cuda;
    t.backend = cuda ? Backend::cuda : Backend::vulkan;
#if VISTF_HAS_CUDA
    if (cuda && ctx) gpu::use_cuda_device_of(*ctx);  // the Vulkan context's GPU, where CUDA has it
#endif
    std::unique_ptr<GpuBmuSearch> gpu;
    if (ctx && !cuda) {
        gpu = std::make_unique<GpuBmuSearch>(*ctx, neurons, dims, count);
        gpu->set_samples(samples, count);
    }
    using Clock = std::chrono::steady_clock;
    auto search = [&] {
        const auto a = Clock::now();
        BmuResult b = cuda ? som_bmu_cuda(t.som, samples, count) : gpu ? gpu->run(t.som) : som_bmu_reference(t.som, samples, count);
        t.bmu_seconds_per_search.push_back(std::chrono::duration<double>(Clock::now() - a).count());
        t.bmu_seconds += t.bmu_seconds_per_search.back();
        if (gpu) t.patches_searched_per_epoch.push_back(static_cast<double>(b.patches_searched) / static_cast<double>(count));
        return b;
    };
    auto mean_distance = [&](const BmuResult& b) {
        double q = 0;
        for (const float d : b.distance2) q += std::sqrt(static_cast<double>(d));
        return q / static_cast<double>(count);
    };
    if (p.mode == SomParams::Mode::batch) {
        for (int e = 1; e <= p.epochs; ++e) {
            progress.throw_if_cancelled("som");
            progress.report("som", static_cast<double>(e - 1) / p.epochs);
            const BmuResult b = search();
            t.quantization_per_epoch.push_back(mean_distance(b));
            const double sigma = sigma_at(e, p.size, p.epochs);
            t.sigma_per_epoch.push_back(sigma);
            const auto a = Clock::now();
            batch_update(t.som, samples, count, b.first, sigma);
            t.update_seconds += std::chrono::duration<double>(Clock::now() - a).count();
        }
    } else {
        // A seeded order per epoch; t runs continuously over the epochs. With a device the
        // steps run on it (som_online.hpp), an epoch per submission; else on the host.
        std::mt19937_64 rng(p.seed ^ 0x9e3779b97f4a7c15ull);
        std::unique_ptr<GpuOnlineSom> online;
        const bool on_device = ctx && !cuda && (p.online_device == SomParams::OnlineDevice::device ||
                                       (p.online_device == SomParams::OnlineDevice::automatic && !ctx->is_cpu_device()));
        if (on_device) online = std::make_unique<GpuOnlineSom>(*ctx, t.som, samples, count);
        t.online_on_device = on_device || cuda;
        OnlineSteps steps;
        steps.sample.resize(count);
        steps.eta.resize(count);
        steps.sigma.resize(count);
        for (int e = 0; e < p.epochs; ++e) {
            progress.throw_if_cancelled("som");
            progress.report("som", static_cast<double>(e) / p.epochs);
            for (std::size_t j = 0; j < count; ++j) steps.sample[j] = static_cast<std::uint32_t>(j);
            for (std::size_t j = count; j > 1; --j) std::swap(steps.sample[j - 1], steps.sample[rng() % j]);
            for (std::size_t j = 0; j < count; ++j) {
                const double time = e + static_cast<double>(j) / static_cast<double>(count);
                steps.eta[j] = static_cast<float>(p.eta0 * std::exp(-time / p.epochs));
                steps.sigma[j] = static_cast<float>(sigma_at(time, p.size, p.epochs));
            }
            const auto a = Clock::now();
            if (cuda) {
                som_online_cuda(t.som, samples, count, steps);
            } else if (online) {
                online->run(steps);
                online->download(t.som);
            } else {
                som_online_reference(t.som, samples, steps);
            }
            t.update_seconds += std::chrono::duration<double>(Clock::now() - a).count();
            t.sigma_per_epoch.push_back(sigma_at(e + 1, p.size, p.epochs));
            t.quantization_per_epoch.push_back(mean_distance(search()));
        }
    }
    const BmuResult final = search();
    t.hits.assign(static_cast<std::size_t>(neurons), 0);
    std::size_t topographic = 0;
    for (std::size_t j = 0; j < count; ++j) {
        t.hits[final.first[j]] += 1;
        if (neurons > 1 && !grid_neighbours(final.first[j], final.second[j], p.size)) ++topographic;
    }
    t.quantization_error = mean_distance(final);
    t.topographic_error = static_cast<double>(topographic) / static_cast<double>(count);
    progress.report("som", 1);
    return t;
}

std::vector<float> u_matrix(const Som& som) {
    const int m = som.size;
    std::vector<float> u(static_cast<std::size_t>(m) * m, 0.0f);
    for (int r = 0; r < m; ++r)
        for (int c = 0; c < m; ++c) {
            double sum = 0;
            int n = 0;
            for (int dr = -1; dr <= 1; ++dr)
                for (int dc = -1; dc <= 1; ++dc) {
                    const int rr = r + dr, cc = c + dc;
                    if ((dr == 0 && dc == 0) || rr < 0 || cc < 0 || rr >= m || cc >= m) continue;
                    sum += std::sqrt(static_cast<double>(squared_distance(som.neuron(static_cast<std::size_t>(r) * m + c),
                                                                          som.neuron(static_cast<std::size_t>(rr) * m + cc), som.dims)));
                    ++n;
                }
            u[static_cast<std::size_t>(r) * m + c] = n ? static_cast<float>(sum / n) : 0.0f;
        }
    return u;
}

}  // namespace vistf
