// The SOM's CUDA launch wrappers (som_cuda.hpp): one thread per sample for the BMU search;
// the online steps in one cooperative launch, which Vulkan cannot express (the shader runs
// them in one workgroup). The arithmetic is in the bodies, shared with the host twin tests.
#include "compute/cluster/som_cuda.hpp"

#include <algorithm>

#include <cooperative_groups.h>

#include "compute/cluster/som_online_body.hpp"
#include "compute/cuda/device_array.cuh"

namespace vistf::cuda {

namespace {

constexpr unsigned kBmuThreads = 128;
constexpr unsigned kOnlineThreads = 256;  // the block reduction below assumes a power of two
constexpr int kMaxReach = 1024;           // k(0..reach) per block; reach <= m - 1 < 1024

__global__ void bmu_kernel(const float* samples, std::uint32_t count, const float* weights, std::uint32_t neurons, int dims, BmuPair* out) {
    const std::uint32_t s = blockIdx.x * blockDim.x + threadIdx.x;
    if (s < count) out[s] = som_bmu_body(samples, weights, neurons, dims, s);
}

struct OnlineArgs {
    float* weights;
    const float* samples;
    const std::uint32_t *sample_of;
    const float *eta, *sigma;
    std::uint32_t steps;
    int m, dims;
    float negligible, reach_factor;
    NeuronDistance* partial;  // per block: its share's BMU
    std::uint32_t* bmus;      // per step
};

__global__ void online_kernel(OnlineArgs a) {
    namespace cg = cooperative_groups;
    cg::grid_group grid = cg::this_grid();
    __shared__ NeuronDistance best[kOnlineThreads];
    __shared__ float kernel[kMaxReach];
    const std::uint32_t n = static_cast<std::uint32_t>(a.m) * a.m;
    const std::uint32_t tid = static_cast<std::uint32_t>(grid.thread_rank()), threads = static_cast<std::uint32_t>(grid.size());
    for (std::uint32_t s = 0; s < a.steps; ++s) {
        const float* x = a.samples + static_cast<std::size_t>(a.sample_of[s]) * a.dims;
        best[threadIdx.x] = som_online_search(x, a.weights, n, a.dims, tid, threads);
        __syncthreads();
        for (unsigned stride = kOnlineThreads / 2; stride > 0; stride >>= 1) {
            if (threadIdx.x < stride && som_online_better(best[threadIdx.x + stride], best[threadIdx.x])) best[threadIdx.x] = best[threadIdx.x + stride];
            __syncthreads();
        }
        if (threadIdx.x == 0) a.partial[blockIdx.x] = best[0];
        grid.sync();  // every block's share is in `partial`
        // Each block combines the shares itself: the same total order, so the same BMU everywhere.
        NeuronDistance bmu = a.partial[0];
        for (unsigned b = 1; b < gridDim.x; ++b)
            if (som_online_better(a.partial[b], bmu)) bmu = a.partial[b];
        const int reach = som_online_reach(a.sigma[s], a.reach_factor, a.m);
        for (int d = static_cast<int>(threadIdx.x); d <= reach; d += static_cast<int>(blockDim.x)) kernel[d] = som_online_kernel(d, a.sigma[s]);
        __syncthreads();  // the kernel table is read by every thread of the block
        const SomBox box = som_online_box(bmu.i, reach, a.m);
        for (std::uint32_t q = tid; q < static_cast<std::uint32_t>(box.size()); q += threads)
            som_online_update(a.weights, x, kernel, box, static_cast<int>(q), a.m, a.dims, a.eta[s], a.negligible);
        if (tid == 0 && a.bmus) a.bmus[s] = bmu.i;
        grid.sync();  // the next search reads the weights this step wrote; `partial` and `kernel` are free again
    }
}

}  // namespace

void som_bmu(const float* samples, std::size_t count, const float* weights, std::uint32_t neurons, int dims, BmuPair* out) {
    if (count == 0) return;
    const DeviceArray<float> x(samples, count * dims), w(weights, static_cast<std::size_t>(neurons) * dims);
    DeviceArray<BmuPair> result(count);
    const unsigned blocks = static_cast<unsigned>((count + kBmuThreads - 1) / kBmuThreads);
    bmu_kernel<<<blocks, kBmuThreads>>>(x.get(), static_cast<std::uint32_t>(count), w.get(), neurons, dims, result.get());
    check_launch("som bmu kernel");
    result.download(out);
}

void som_online(float* weights, int m, int dims, const float* samples, std::size_t sample_count, const OnlineStepsView& steps, float negligible,
                float reach_factor, std::uint32_t* bmus) {
    if (steps.count == 0) return;
    if (m < 1 || m > kMaxReach) throw DeviceError("CUDA online SOM: map side 1..1024");
    int device = 0, cooperative = 0, sms = 0, per_sm = 0;
    check(cudaGetDevice(&device), "cudaGetDevice");
    check(cudaDeviceGetAttribute(&cooperative, cudaDevAttrCooperativeLaunch, device), "cudaDeviceGetAttribute");
    if (!cooperative) throw DeviceError("CUDA online SOM: the GPU has no cooperative launch");
    check(cudaDeviceGetAttribute(&sms, cudaDevAttrMultiProcessorCount, device), "cudaDeviceGetAttribute");
    check(cudaOccupancyMaxActiveBlocksPerMultiprocessor(&per_sm, online_kernel, kOnlineThreads, 0), "cudaOccupancyMaxActiveBlocksPerMultiprocessor");
    // All blocks must be resident for grid.sync(); no more than the map needs for its search.
    const std::size_t neurons = static_cast<std::size_t>(m) * m;
    const unsigned blocks = static_cast<unsigned>(std::max<std::size_t>(
        1, std::min<std::size_t>(static_cast<std::size_t>(sms) * std::max(per_sm, 1), (neurons + kOnlineThreads - 1) / kOnlineThreads)));
    DeviceArray<float> w(weights, neurons * dims);
    const DeviceArray<float> x(samples, sample_count * dims), eta(steps.eta, steps.count), sigma(steps.sigma, steps.count);
    const DeviceArray<std::uint32_t> order(steps.sample_of, steps.count);
    DeviceArray<NeuronDistance> partial(blocks);
    DeviceArray<std::uint32_t> result(bmus ? steps.count : 0);
    OnlineArgs args{w.get(), x.get(), order.get(), eta.get(), sigma.get(), static_cast<std::uint32_t>(steps.count), m, dims, negligible,
                    reach_factor, partial.get(), bmus ? result.get() : nullptr};
    void* params[] = {&args};
    check(cudaLaunchCooperativeKernel(reinterpret_cast<const void*>(online_kernel), dim3(blocks), dim3(kOnlineThreads), params, 0, nullptr),
          "cudaLaunchCooperativeKernel (online SOM)");
    check_launch("online SOM kernel");
    w.download(weights);
    if (bmus) result.download(bmus);
}

}  // namespace vistf::cuda
