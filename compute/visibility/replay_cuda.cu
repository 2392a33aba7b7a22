// The visibility replay's launch wrapper (replay_cuda.hpp): one thread per ray, each run's
// sum added to its bin by one 64-bit atomic, as visibility_replay.comp does.
#include "compute/visibility/replay_cuda.hpp"

#include "compute/cuda/device_array.cuh"
#include "compute/visibility/replay_body.hpp"

namespace vistf::cuda {

namespace {

constexpr unsigned kThreads = 128;

__global__ void replay_kernel(const std::uint32_t* heads, std::uint32_t rays, const std::uint32_t* blocks, const float* opacity, const float* termination,
                              std::uint32_t rays_per_view, unsigned long long* sums) {
    const std::uint32_t ray = blockIdx.x * blockDim.x + threadIdx.x;
    if (ray >= rays) return;
    replay_ray_body(heads, blocks, opacity, ray, termination[ray / rays_per_view], [sums](std::uint32_t bin, std::uint64_t e) {
        if (e) atomicAdd(sums + bin, static_cast<unsigned long long>(e));
    });
}

}  // namespace

struct CudaReplay::State {
    std::uint32_t rays, rays_per_view;
    DeviceArray<std::uint32_t> heads, blocks;
    DeviceArray<float> termination;
    std::size_t bins = 0;
    std::unique_ptr<DeviceArray<float>> opacity;
    std::unique_ptr<DeviceArray<unsigned long long>> sums;
};

CudaReplay::CudaReplay(std::span<const std::uint32_t> heads, std::span<const std::uint32_t> blocks, const std::vector<float>& termination,
                       std::uint32_t rays_per_view) {
    if (heads.size() > 0xffffffffu || rays_per_view == 0 || (!heads.empty() && (heads.size() - 1) / rays_per_view >= termination.size()))
        throw DeviceError("CUDA replay: the rays do not match the views");
    s_.reset(new State{static_cast<std::uint32_t>(heads.size()), rays_per_view, DeviceArray<std::uint32_t>(heads.data(), heads.size()),
                       DeviceArray<std::uint32_t>(blocks.data(), blocks.size()), DeviceArray<float>(termination.data(), termination.size())});
}

CudaReplay::~CudaReplay() = default;

void CudaReplay::add(const std::vector<float>& opacity, std::uint64_t* sums) {
    if (s_->rays == 0) return;
    if (opacity.size() != s_->bins) {  // the bin count is the same for every table of a run
        s_->bins = opacity.size();
        s_->opacity = std::make_unique<DeviceArray<float>>(s_->bins);
        s_->sums = std::make_unique<DeviceArray<unsigned long long>>(s_->bins);
    }
    check(cudaMemcpy(s_->opacity->get(), opacity.data(), s_->bins * sizeof(float), cudaMemcpyHostToDevice), "cudaMemcpy (opacity)");
    s_->sums->zero();
    replay_kernel<<<(s_->rays + kThreads - 1) / kThreads, kThreads>>>(s_->heads.get(), s_->rays, s_->blocks.get(), s_->opacity->get(),
                                                                      s_->termination.get(), s_->rays_per_view, s_->sums->get());
    check_launch("visibility replay kernel");
    std::vector<unsigned long long> part(s_->bins);
    s_->sums->download(part.data());
    for (std::size_t b = 0; b < s_->bins; ++b) sums[b] += part[b];
}

}  // namespace vistf::cuda
