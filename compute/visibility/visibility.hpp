#pragma once
// Observed visibility per intensity x gradient-magnitude bin (Wang, Chapter 3): rays from a
// set of viewpoints with the renderer's sampling; per bin, e(b) = sum of (1 - alpha_in)
// over its samples z, and vis(b) = sum of (1 - alpha_in) alpha(z) = alpha(b) e(b), since all
// samples of a bin share its opacity. The GPU kernels are shaders/visibility.comp (march)
// and visibility_runs.comp + visibility_replay.comp (record once, replay per opacity
// table); visibility_reference is their plain C++ twin.
#include <cstdint>
#include <memory>
#include <vector>

#include "compute/visibility/host_replay.hpp"
#include "compute/visibility/visibility_bins.hpp"
#include "engine/gpu/backend.hpp"
#include "engine/gpu/buffer.hpp"
#include "engine/gpu/compute_pipeline.hpp"
#include "engine/gpu/image3d.hpp"
#include "engine/gpu/sequence.hpp"
#include "engine/render/device_volume.hpp"
#include "engine/render/render_inputs.hpp"

namespace vistf {

namespace cuda {
class CudaReplay;
}

/// The ray budget: a distribution over a few thousand bins needs far fewer rays than a 512²
/// grid. On the 512 x 512 x 40 DICOM series, 256 rays per side cut the optimisation from
/// 35.4 s to 9.9 s; the D_JS of the designed TF, measured on the full 512² grid, went from
/// 0.0584 to 0.0593 (BENCHMARKS.md, bench/ray_budget_bench.cpp).
inline constexpr std::uint32_t kDefaultRaysPerSide = 256;

struct VisibilityParams {
    int views = 6;                 ///< 6: the axis views; otherwise evenly spread on a sphere
    /// Rays per view side; 0: the volume's largest dimension, at most kDefaultRaysPerSide.
    std::uint32_t image = 0;
    double step = 0.5;             ///< sample distance in voxels, as the renderer's
    std::uint32_t intensity_bins = 256, gradient_bins = 16;
    bool jitter = false;
    std::uint32_t seed = 1;
    double early_termination = 1.0;  ///< 1: rays run through the whole volume
    /// Record each ray's bin runs once (visibility_runs.comp) and re-accumulate them for
    /// every new opacity table (visibility_replay.comp): the same sums bit for bit, without
    /// sampling the volume again. Falls back to marching when the runs would not fit.
    bool replay = true;
    /// Where the replay runs. automatic: on the host's threads when the device is a CPU
    /// driver (lavapipe), where the shader's one atomic per run costs 10-20x more than a
    /// thread's own sums (host_replay.hpp); otherwise on the device. Same sums bit for bit.
    enum class ReplayOn { automatic, device, host } replay_on = ReplayOn::automatic;
    std::uint64_t run_buffer_bytes = 0;  ///< largest run buffer (0: maxStorageBufferRange); tests force chunks
    /// cuda: the replay by the CUDA kernel (replay_cuda.hpp) on an NVIDIA GPU, the runs copied
    /// to it once after the Vulkan recording pass; resolve it with resolve_backend first.
    /// Same sums bit for bit. Without replay (the runs do not fit) the march stays on Vulkan.
    Backend backend = Backend::vulkan;
};

/// Throws InvalidParameter naming the first parameter out of range.
void validate(const VisibilityParams& params);

/// Orthographic cameras for `count` viewpoints: the six axis views for 6, else a Fibonacci
/// sphere (deterministic).
std::vector<CameraSpec> visibility_cameras(int count);

/// One RenderParams per view (image size, step, bins, intensity over the volume's range).
std::vector<RenderParams> visibility_params(const VolumeRenderData& vol, const VisibilityParams& params);

/// Bins by label instead of intensity x gradient magnitude (the shaders' LABEL_BINS): each
/// sample falls in the bin of its label, by the rule a label hook renders it with.
struct LabelBins {
    const std::vector<std::uint16_t>* ids = nullptr;  ///< one per voxel, each < the bin count; null: no labels
    bool smooth = true;  ///< LabelHook::smooth: the 8 neighbours' membership, else the nearest voxel
};

/// Plain C++ reference of shaders/visibility.comp on the same inputs (fixed-point sums too).
VisibilityBins visibility_reference(const VolumeRenderData& vol, const std::vector<float>& corrected, const std::vector<RenderParams>& views,
                                    const LabelBins& labels = {});

/// The volume resident on the device; compute() runs all views in one submission.
class GpuVisibility {
public:
    /// Reads `volume`'s magnitude-only images (uploaded there once, shared with the histograms);
    /// `volume` must outlive this object.
    /// With `labels` (their ids uploaded here), bins are label ids instead: params.intensity_bins
    /// of them, gradient_bins 1 (the visibility of a label overview).
    GpuVisibility(const DeviceVolume& volume, const VisibilityParams& params, const LabelBins& labels = {});
    /// Uploads `vol` for itself (tests, one-off uses).
    GpuVisibility(const gpu::Context& ctx, const VolumeRenderData& vol, const VisibilityParams& params);
    VisibilityBins compute(const std::vector<float>& corrected_opacity);
    const std::vector<RenderParams>& views() const { return views_; }
    /// Runs recorded for replay (by the first compute(), which also gives its result); 0 before
    /// that, and when compute() marches the volume every time.
    std::uint64_t recorded_runs() const { return recorded_runs_; }
    /// Buffers (chunks of consecutive views) the runs are kept in.
    std::size_t run_chunks() const { return chunks_.size(); }
    /// True when the runs were read back and are replayed on the host's threads.
    bool replays_on_host() const { return !host_runs_.empty(); }
    /// True when the runs were copied to CUDA and are replayed there (params.backend cuda).
    bool replays_on_cuda() const { return !cuda_runs_.empty(); }

private:
    GpuVisibility(std::unique_ptr<DeviceVolume> owned, const VisibilityParams& params);
    /// Records the runs (first compute() call); true when that pass also left the sums of the
    /// current opacity table in sums_.
    bool record_runs();
    bool recording_tried_ = false;

    const gpu::Context& ctx_;
    VisibilityParams params_;
    std::vector<RenderParams> views_;
    std::unique_ptr<DeviceVolume> owned_;  // only with the uploading constructor
    const gpu::Image3D* volume_ = nullptr;
    const gpu::Image3D* gradient_ = nullptr;
    const gpu::Image3D* no_data_ = nullptr;
    std::uint32_t no_data_flag_ = 0;  // the kernels' NO_DATA specialization constant
    std::unique_ptr<gpu::Image3D> labels_;  // R16 ids, or a 1-voxel placeholder
    std::uint32_t label_flag_ = 0;          // the kernels' LABEL_BINS: 0 none, 1 nearest, 2 smooth
    vk::raii::Sampler sampler_{nullptr};
    std::unique_ptr<gpu::Buffer> views_buf_, opacity_, sums_;
    std::unique_ptr<gpu::ComputePipeline> pipeline_;
    vk::DescriptorSet set_{};
    // Replay (when the runs fit): per chunk of consecutive views, the first block of each
    // ray and the linked 16-word blocks of runs (each within maxStorageBufferRange).
    struct RunChunk {
        std::uint32_t first_view = 0, views = 0;
        std::unique_ptr<gpu::Buffer> heads, runs;
        std::uint64_t used_blocks = 0;
        vk::DescriptorSet set{};
    };
    /// Reads every chunk's runs back for the host replay and frees their device buffers.
    void move_runs_to_host();
    std::uint64_t max_samples_per_ray_ = 0;  // bounds the block pool of small volumes
    std::uint64_t recorded_runs_ = 0;
    std::vector<RunChunk> chunks_;
    std::unique_ptr<gpu::ComputePipeline> replay_;
    std::unique_ptr<gpu::Sequence> evaluate_;  // every evaluation after the first: recorded once
    std::vector<HostRuns> host_runs_;            // the runs, when replayed on the host
    /// Reads every chunk's runs back into CUDA and frees their Vulkan buffers.
    void move_runs_to_cuda();
    // The runs, when replayed by CUDA: shared_ptr, whose deleter is bound where it is made
    // (visibility.cpp, VISTF_CUDA builds only), so builds without CUDA never name its destructor.
    std::vector<std::shared_ptr<cuda::CudaReplay>> cuda_runs_;
};

}  // namespace vistf
