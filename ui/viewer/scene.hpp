#pragma once
// What the viewer shows, on the engine: the open volume (host, prepared, uploaded once), the
// current TF, and the pictures of it — the 3-D view by the GPU ray caster and axis-aligned
// slices with window/level. No window-system or Vulkan code here: pictures are RGBA8 pixels.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "engine/gpu/context.hpp"
#include "engine/io/volume_reader.hpp"
#include "engine/render/camera.hpp"
#include "engine/render/device_volume.hpp"
#include "engine/render/gpu_renderer.hpp"
#include "engine/tf/transfer_function.hpp"
#include "ui/viewer/pixels.hpp"

namespace vistf::viewer {

/// Slice orientations, each drawn with the named axes to the right and up.
enum class SliceAxis { axial = 2, coronal = 1, sagittal = 0 };  // the axis held fixed

class Scene {
public:
    explicit Scene(const gpu::Context& ctx) : ctx_(ctx) {}

    /// Reads and uploads `path`. On any error it throws and keeps what was open before.
    void open(const std::string& path, const io::ReadOptions& options = {});
    bool has_volume() const { return volume_ != nullptr; }
    const Volume& volume() const { return *volume_; }
    /// The same, for work on another thread: immutable, and kept alive after another is opened.
    std::shared_ptr<const Volume> shared_volume() const { return volume_; }
    /// How the open volume faces the camera: its file's patient axes, as `vistf render` shows them.
    const ViewFrame& frame() const { return frame_; }
    const VolumeRenderData& render_data() const { return *render_data_; }
    /// The same, for work on another thread: immutable, and kept alive while the scene moves
    /// on to another preparation (a new gradient maximum) or volume. It never carries the
    /// view's label or opacity hooks (set_labels, set_opacity_multiplier), which the scene
    /// keeps beside it, so that editing them cannot touch what a job reads.
    std::shared_ptr<const VolumeRenderData> shared_render_data() const { return render_data_; }
    /// The same, prepared first for the current TF's gradient maximum (as the CLI prepares
    /// the volume for a TF it exports): set_tf prepares lazily, at the next render.
    std::shared_ptr<const VolumeRenderData> render_data_for_tf() {
        if (volume_) prepare_gradients();
        return render_data_;
    }
    /// Counts of the volumes opened and of the TFs set, so work started on one can tell
    /// that it no longer belongs to what is open (reopening the same file counts too).
    std::uint64_t volume_generation() const { return volume_generation_; }
    std::uint64_t tf_generation() const { return tf_generation_; }
    const std::string& path() const { return path_; }

    /// The TF drawn from now on; a TF with its own gradient maximum re-prepares the gradients.
    void set_tf(const TransferFunction& tf);
    const TransferFunction& tf() const { return tf_; }
    /// Lighting, step, background and exposure of the 3-D view.
    RenderSettings settings;

    /// The 3-D view at `width` x `height`, rendered at 1/`divisor` of that resolution and
    /// enlarged (the coarse frames while the camera moves). Exposure: automatic on full
    /// frames; coarse frames reuse the last full frame's gain so the picture does not flicker.
    Pixels render(const CameraSpec& camera, std::uint32_t width, std::uint32_t height, int divisor);
    double last_gain() const { return gain_; }

    /// Slice `index` across `axis`, grey by window/level, fitted into width x height with the
    /// voxel spacing's aspect (letterboxed in black).
    Pixels slice(SliceAxis axis, std::size_t index, double window, double level, std::uint32_t width, std::uint32_t height) const;
    /// While set, the 3-D view shows this label hook (the clusters tab) instead of the TF;
    /// nullopt: the TF again. Opening another volume clears it.
    void set_labels(std::optional<LabelHook> labels);
    bool has_labels() const { return labels_.has_value(); }
    /// While set, the TF's opacity is scaled per voxel (nearest) by this factor (the rules
    /// tab's enhancement, eq. 5.3); nullopt: plain again. Opening another volume clears it.
    void set_opacity_multiplier(std::optional<std::vector<float>> multiplier);
    bool has_opacity_multiplier() const { return multiplier_.has_value(); }
    /// The log IGM histogram (256 x 64 bins over the range and the gradient maximum the
    /// renderer uses), computed on the device on first use after each upload.
    const std::vector<float>& log_igm();
    static constexpr std::uint32_t kIgmBins[2] = {256, 64};
    /// Window and level showing the 1st..99th percentile of the voxels.
    std::array<double, 2> default_window() const { return default_window_; }

private:
    /// A renderer for the device volume with the view's hooks (labels, opacity multiplier).
    void make_renderer();
    /// Sets one hook (labels_ or multiplier_) and renders with it from now on.
    template <class Hook>
    void replace_hook(std::optional<Hook>& hook, std::optional<Hook> value);
    RenderHooks hooks() const;
    void prepare_for_tf();
    /// Uploads the volume again when the TF's gradient maximum differs from the prepared one.
    void prepare_gradients();
    /// Prepares and uploads `volume` for the current TF's gradient maximum.
    void upload(const Volume& volume);
    const gpu::Context& ctx_;
    std::string path_;
    std::shared_ptr<const Volume> volume_;
    ViewFrame frame_;
    std::shared_ptr<const VolumeRenderData> render_data_;  // never changed once made: jobs share it
    std::unique_ptr<DeviceVolume> device_volume_;
    std::unique_ptr<GpuRenderer> renderer_;
    TransferFunction tf_;
    std::optional<double> prepared_gradient_max_;  // what render_data_ was prepared with
    std::optional<TfRenderData> tf_data_;
    std::vector<float> log_igm_;
    std::optional<LabelHook> labels_;
    std::optional<std::vector<float>> multiplier_;
    double gain_ = 1;
    std::uint64_t volume_generation_ = 0, tf_generation_ = 0;
    std::array<double, 2> default_window_{1, 0.5};
};

/// `image` enlarged or reduced to width x height by nearest neighbour.
Pixels resize_nearest(const Pixels& image, std::uint32_t width, std::uint32_t height);

}  // namespace vistf::viewer
