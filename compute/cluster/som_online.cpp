#include "compute/cluster/som_online.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <shaders/spirv.hpp>

#include "compute/cluster/som_online_body.hpp"
#include "compute/cluster/som_online_host.hpp"
#include "engine/gpu/barriers.hpp"
#include "engine/gpu/buffer.hpp"
#include "engine/gpu/compute_pipeline.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/parallel.hpp"
#if VISTF_HAS_CUDA
#include "compute/cluster/som_cuda.hpp"
#endif

namespace vistf {

namespace {

constexpr float kNegligible = kOnlineNegligible;
constexpr std::uint32_t kGroup = 256;   // the shader's local size
constexpr int kMaxSide = 1024;          // its kernel table
constexpr int kMaxDims = 8;             // its sample registers

// How far the kernel reaches before it falls below kNegligible: ceil(sigma x this).
float reach_factor() { return static_cast<float>(std::sqrt(-2.0 * std::log(static_cast<double>(kNegligible)))); }

void check(const Som& som, const OnlineSteps& steps) {
    if (som.size < 1 || som.size > kMaxSide || som.dims < 1 || som.dims > kMaxDims) throw std::invalid_argument("online SOM: map side 1..1024, 1..8 features");
    if (steps.eta.size() != steps.sample.size() || steps.sigma.size() != steps.sample.size()) throw std::invalid_argument("online SOM: one eta and sigma per step");
}

struct Push {
    std::uint32_t m, dims, first, count;
    float negligible, reach_factor;
};
static_assert(sizeof(Push) == 24);

}  // namespace

float som_online_reach_factor() { return reach_factor(); }

// The one implementation, shared with the CUDA kernel (som_online_body.hpp); it mirrors
// shaders/som_online.comp's kernel_exp operation for operation.
float kernel_exp(float x) { return kernel_exp_body(x); }

void som_online_reference(Som& som, const std::vector<float>& samples, const OnlineSteps& steps, std::vector<std::uint32_t>* bmus) {
    check(som, steps);
    // Threads pay off from a few thousand neurons (a barrier per step).
    const std::size_t n = static_cast<std::size_t>(som.size) * som.size;
    const unsigned workers = n >= 4096 ? std::max(1u, std::min(worker_count(0), 8u)) : 1u;
    som_online_host(som, samples, steps, bmus, workers);
}

void som_online_cuda(Som& som, const std::vector<float>& samples, std::size_t count, const OnlineSteps& steps, std::vector<std::uint32_t>* bmus) {
    check(som, steps);
    if (samples.size() < count * static_cast<std::size_t>(som.dims)) throw std::invalid_argument("online SOM: fewer samples than count");
    for (const std::uint32_t j : steps.sample)
        if (j >= count) throw std::invalid_argument("online SOM: a step's sample is out of range");
#if VISTF_HAS_CUDA
    if (bmus) bmus->assign(steps.sample.size(), 0);
    cuda::som_online(som.weights.data(), som.size, som.dims, samples.data(), count, {steps.sample.data(), steps.eta.data(), steps.sigma.data(), steps.sample.size()},
                     kNegligible, reach_factor(), bmus ? bmus->data() : nullptr);
#else
    (void)bmus;
    throw DeviceError("online SOM on CUDA: " + cuda_unavailable_reason());
#endif
}

struct GpuOnlineSom::State {
    const gpu::Context& ctx;
    int m, dims;
    std::size_t max_steps;  // per submission: one epoch
    gpu::ComputePipeline pipeline;
    gpu::Buffer weights, samples, order, rates, bmus;
    vk::DescriptorSet set;
    State(const gpu::Context& c, const Som& som, const std::vector<float>& x, std::size_t count)
        : ctx(c), m(som.size), dims(som.dims), max_steps(std::max<std::size_t>(count, 1)),
          pipeline(c, {.spirv = spirv::som_online,
                       .bindings = std::vector<vk::DescriptorType>(5, vk::DescriptorType::eStorageBuffer),
                       .push_constant_bytes = sizeof(Push),
                       .specialization = {kGroup, 1, 1},
                       .max_sets = 1}),
          weights(c, som.weights.size() * 4, vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device),
          samples(c, std::max<std::size_t>(4, count * som.dims * 4), vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device),
          order(c, max_steps * 4, vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device),
          rates(c, max_steps * 8, vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device),
          bmus(c, max_steps * 4, vk::BufferUsageFlagBits::eStorageBuffer, gpu::MemoryUse::device) {
        weights.upload_span(std::span(som.weights));
        if (count) samples.upload(std::as_bytes(std::span(x.data(), count * som.dims)));
        const gpu::Resource res[] = {gpu::Resource::storage_buffer(weights), gpu::Resource::storage_buffer(samples), gpu::Resource::storage_buffer(order),
                                     gpu::Resource::storage_buffer(rates), gpu::Resource::storage_buffer(bmus)};
        set = pipeline.make_set(res);
    }
};

GpuOnlineSom::GpuOnlineSom(const gpu::Context& ctx, const Som& initial, const std::vector<float>& samples, std::size_t count) {
    check(initial, {});
    if (samples.size() < count * static_cast<std::size_t>(initial.dims)) throw std::invalid_argument("online SOM: fewer samples than count");
    s_ = std::make_unique<State>(ctx, initial, samples, count);
}

GpuOnlineSom::~GpuOnlineSom() = default;

void GpuOnlineSom::run(const OnlineSteps& steps, std::vector<std::uint32_t>* bmus, std::uint32_t per_dispatch) {
    Som shape{s_->m, s_->dims, {}};
    check(shape, steps);
    if (per_dispatch == 0) throw std::invalid_argument("online SOM: at least one step per dispatch");
    const std::size_t total = steps.sample.size();
    if (bmus) bmus->clear();
    for (std::size_t begin = 0; begin < total; begin += s_->max_steps) {
        const std::size_t count = std::min(s_->max_steps, total - begin);
        std::vector<float> rates(2 * count);
        for (std::size_t s = 0; s < count; ++s) {
            rates[2 * s] = steps.eta[begin + s];
            rates[2 * s + 1] = steps.sigma[begin + s];
        }
        s_->order.upload(std::as_bytes(std::span(steps.sample.data() + begin, count)));
        s_->rates.upload_span(std::span<const float>(rates));
        Push push{static_cast<std::uint32_t>(s_->m), static_cast<std::uint32_t>(s_->dims), 0, 0, kNegligible, reach_factor()};
        s_->ctx.submit_and_wait([&](vk::CommandBuffer cmd) {
            for (std::size_t first = 0; first < count; first += per_dispatch) {
                push.first = static_cast<std::uint32_t>(first);
                push.count = static_cast<std::uint32_t>(std::min<std::size_t>(per_dispatch, count - first));
                s_->pipeline.dispatch(cmd, s_->set, {1, 1, 1}, push);
                gpu::barrier::compute_to_compute(cmd);  // the next steps read the weights these wrote
            }
            gpu::barrier::compute_to_host(cmd);
        });
        if (bmus) {
            const auto part = s_->bmus.download_vector<std::uint32_t>(count);
            bmus->insert(bmus->end(), part.begin(), part.end());
        }
    }
}

void GpuOnlineSom::download(Som& som) const {
    som.size = s_->m;
    som.dims = s_->dims;
    som.weights = s_->weights.download_vector<float>(static_cast<std::size_t>(s_->m) * s_->m * s_->dims);
}

}  // namespace vistf
