#pragma once
// The first level of the two-level clustering: a self-organizing map (Kohonen) over the
// normalised voxel features of a training sample, m x m neurons on a square grid.
//
// Online SOM (the thesis's, eq. 4.1-4.4), one sample at a time in a seeded order:
//   BMU = argmin_i |x - w_i(t)| over all neurons, ties to the lowest index;
//   w_i(t+1) = w_i(t) + eta(t) h_{i,BMU}(t) (x - w_i(t)),  eta(t) = eta0 exp(-t / T);
//   h = exp(-d^2 / (2 sigma(t)^2)) with d the grid distance, sigma(t) = sigma0 exp(-t / tau),
//   tau = T / log(sigma0), sigma0 = sqrt(2) m; t in epochs, continuous within an epoch, T the
//   number of epochs, so sigma ends near 1. Neurons where h < 1e-6 are not touched.
// Batch SOM (Kohonen's batch map, the default): per epoch e = 1..T every sample's BMU, then
//   w_i = sum_j h_{i,BMU_j} x_j / sum_j h_{i,BMU_j} at sigma(e) (neurons with no sample within
//   reach keep their weights).
// The BMU search runs on the GPU (shaders/som_bmu.comp; som_bmu_reference is its twin); the
// host does the updates.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/gpu/backend.hpp"
#include "engine/gpu/context.hpp"
#include "engine/util/progress.hpp"

namespace vistf {

struct Som {
    int size = 0;      ///< m: the map is m x m, neuron i at column i % m, row i / m
    int dims = 0;      ///< feature columns
    std::vector<float> weights;  ///< m*m x dims
    const float* neuron(std::size_t i) const { return weights.data() + i * static_cast<std::size_t>(dims); }
};

struct SomParams {
    int size = 256;
    int epochs = 10;
    enum class Mode { batch, online } mode = Mode::batch;
    enum class Init { pca, random } init = Init::pca;
    double eta0 = 0.1;
    std::uint32_t seed = 0;
    /// Online mode: its steps on the device (shaders/som_online.comp) or on the host (the same
    /// arithmetic, som_online_reference). auto: the device unless it is a CPU implementation,
    /// where one workgroup stepping through 200k dependent steps is ~6x slower than the host.
    enum class OnlineDevice { automatic, device, host } online_device = OnlineDevice::automatic;
    /// cuda: the BMU searches and the online steps by the CUDA kernels (som_cuda.hpp) instead
    /// of Vulkan or the host; resolve it with resolve_backend first. automatic is vulkan here.
    Backend backend = Backend::vulkan;
};
void validate(const SomParams& params);
/// "batch" or "online"; throws OptionError naming {mode}.
SomParams::Mode parse_som_mode(const std::string& name);
/// The name parse_som_mode reads.
const char* som_mode_name(SomParams::Mode mode);
/// "pca" or "random"; throws OptionError naming {init}.
SomParams::Init parse_som_init(const std::string& name);

/// Per sample: its best and second-best neurons and the squared distance to the best.
struct BmuResult {
    std::vector<std::uint32_t> first, second;
    std::vector<float> distance2;
    std::uint64_t patches_searched = 0;  ///< GPU: over all samples, of the map's patches of 8 x 8 neurons
};
BmuResult som_bmu_reference(const Som& som, const std::vector<float>& samples, std::size_t count);
/// The same result by the CUDA kernel (a VISTF_CUDA build on an NVIDIA GPU; else DeviceError).
BmuResult som_bmu_cuda(const Som& som, const std::vector<float>& samples, std::size_t count);

/// The BMU kernel with its buffers, reused over the epochs.
class GpuBmuSearch {
public:
    GpuBmuSearch(const gpu::Context& ctx, int neurons, int dims, std::size_t max_samples);
    ~GpuBmuSearch();
    GpuBmuSearch(const GpuBmuSearch&) = delete;
    GpuBmuSearch& operator=(const GpuBmuSearch&) = delete;
    void set_samples(const std::vector<float>& samples, std::size_t count);
    BmuResult run(const Som& som);

private:
    struct State;
    std::unique_ptr<State> s_;
};

struct SomTraining {
    Som som;
    std::vector<std::uint32_t> hits;             ///< per neuron: training samples it is the BMU of
    double quantization_error = 0;               ///< mean |x - w_BMU| over the sample
    double topographic_error = 0;                ///< fraction whose two best neurons are not 8-neighbours
    std::vector<double> quantization_per_epoch;  ///< before each epoch's update (batch), after (online)
    std::vector<double> sigma_per_epoch;
    std::size_t samples = 0;
    double bmu_seconds = 0, update_seconds = 0;  ///< where the training time went
    std::vector<double> bmu_seconds_per_search;
    std::vector<double> patches_searched_per_epoch;  ///< GPU: mean patches searched per sample, of patches()
    bool online_on_device = false;               ///< online mode: whether the steps ran on the device
    Backend backend = Backend::vulkan;           ///< what ran the searches and steps (vulkan also for the host's)
};

/// `samples`: count x dims normalised features. `ctx` null: BMUs by the C++ reference.
/// Reports "som" per epoch; checks cancellation between epochs.
SomTraining train_som(const gpu::Context* ctx, const std::vector<float>& samples, std::size_t count, int dims, const SomParams& params,
                      const Progress& progress = Progress::none());

/// The initial map: the sample's first two principal axes spanned over +-2 standard deviations,
/// or (Init::random) seeded random samples.
Som initial_som(const std::vector<float>& samples, std::size_t count, int dims, const SomParams& params);

/// Mean distance of each neuron's weights to those of its 8 grid neighbours (fewer at the edge).
std::vector<float> u_matrix(const Som& som);

}  // namespace vistf
