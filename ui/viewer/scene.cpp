#include "ui/viewer/scene.hpp"

#include <algorithm>
#include <cmath>

#include "compute/histogram/igm_histogram.hpp"
#include "engine/render/exposure.hpp"
#include "engine/volume/volume_stats.hpp"
#include "ui/viewer/slice_fit.hpp"

namespace vistf::viewer {

void Scene::open(const std::string& path, const io::ReadOptions& options) {
    // Everything is built aside and swapped in only when it all worked.
    auto volume = std::make_unique<Volume>(io::read_volume(path, options));
    const VolumeStats stats = compute_stats(*volume);
    std::optional<LabelHook> labels = std::move(labels_);
    std::optional<std::vector<float>> multiplier = std::move(multiplier_);
    labels_.reset();  // they belong to the volume open before
    multiplier_.reset();
    const TransferFunction tf_before = tf_;
    tf_ = gradient_in_mm(tf_, volume->spacing);  // a TF read before any volume (Slicer's gradient unit)
    try {
        upload(*volume);
    } catch (...) {
        labels_ = std::move(labels);
        multiplier_ = std::move(multiplier);
        tf_ = tf_before;
        throw;
    }
    volume_ = std::move(volume);
    frame_ = view_frame(volume_->patient_axes);
    path_ = path;
    ++volume_generation_;
    const double lo = stats.percentiles[0], hi = stats.percentiles[4];
    default_window_ = {std::max(hi - lo, 1e-9), 0.5 * (lo + hi)};
    tf_data_.reset();
}

void Scene::upload(const Volume& volume) {
    // Built aside and swapped in only when it all worked; the old renderer goes first, as it
    // reads the old device volume.
    auto data = std::make_shared<const VolumeRenderData>(prepare_volume(volume, tf_.gradient_max));
    auto device_volume = std::make_unique<DeviceVolume>(ctx_, *data);
    auto renderer = std::make_unique<GpuRenderer>(*device_volume, hooks());
    renderer_.reset();
    device_volume_ = std::move(device_volume);
    renderer_ = std::move(renderer);
    render_data_ = std::move(data);
    prepared_gradient_max_ = tf_.gradient_max;
    tf_data_.reset();
    log_igm_.clear();
}

RenderHooks Scene::hooks() const { return {labels_ ? &*labels_ : nullptr, multiplier_ ? &*multiplier_ : nullptr}; }

void Scene::make_renderer() {
    // Built aside: if it throws (a hook of the wrong size, no device memory), the old one stays.
    auto renderer = std::make_unique<GpuRenderer>(*device_volume_, hooks());
    renderer_ = std::move(renderer);
    tf_data_.reset();  // the new renderer needs the TF too
}

// The hooks change beside the prepared volume, never in it: a job may be reading that. On an
// error the scene keeps the hook and the renderer it had.
template <class Hook>
void Scene::replace_hook(std::optional<Hook>& hook, std::optional<Hook> value) {
    if (!render_data_) return;
    std::swap(hook, value);
    try {
        make_renderer();
    } catch (...) {
        std::swap(hook, value);
        throw;
    }
}

void Scene::set_labels(std::optional<LabelHook> labels) { replace_hook(labels_, std::move(labels)); }

void Scene::set_opacity_multiplier(std::optional<std::vector<float>> multiplier) { replace_hook(multiplier_, std::move(multiplier)); }

const std::vector<float>& Scene::log_igm() {
    if (log_igm_.empty() && device_volume_) {
        prepare_gradients();  // the gradients the TF's y axis means
        log_igm_ = log_map(igm_histogram_gpu(*device_volume_, static_cast<int>(kIgmBins[0]), static_cast<int>(kIgmBins[1]))).values;
    }
    return log_igm_;
}

void Scene::set_tf(const TransferFunction& tf) {
    tf_ = volume_ ? gradient_in_mm(tf, volume_->spacing) : tf;
    tf_data_.reset();
    ++tf_generation_;
}

void Scene::prepare_gradients() {
    if (tf_.gradient_max != prepared_gradient_max_) upload(*volume_);  // the gradients are normalised by it
}

void Scene::prepare_for_tf() {
    prepare_gradients();
    if (!tf_data_ || tf_data_->step != settings.step) {
        tf_data_ = prepare_tf(tf_, *render_data_, settings.step);
        renderer_->set_transfer_function(*tf_data_);
    }
}

Pixels Scene::render(const CameraSpec& camera, std::uint32_t width, std::uint32_t height, int divisor) {
    if (!volume_ || width == 0 || height == 0) return {};
    prepare_for_tf();
    divisor = std::max(divisor, 1);
    RenderSettings s = for_exposure(settings);
    s.width = std::max<std::uint32_t>(width / divisor, 1);
    s.height = std::max<std::uint32_t>(height / divisor, 1);
    CameraSpec shown = camera;
    shown.frame = frame_;
    std::vector<RgbaImage> images{renderer_->render(make_render_params(make_camera(shown, render_data_->extent), s, *render_data_, *tf_data_, hooks()))};
    const bool full = divisor == 1;
    const ExposureStats e = expose(images, full ? settings.exposure : gain_, settings.background);
    if (full) gain_ = e.gain;
    Pixels p{images[0].width, images[0].height, images[0].to_rgba8()};
    return full ? p : resize_nearest(p, width, height);
}

Pixels Scene::slice(SliceAxis axis, std::size_t index, double window, double level, std::uint32_t width, std::uint32_t height) const {
    Pixels out{width, height, std::vector<std::uint8_t>(std::size_t{width} * height * 4, 0)};
    for (std::size_t i = 3; i < out.rgba.size(); i += 4) out.rgba[i] = 255;
    if (!volume_ || width == 0 || height == 0) return out;
    const Volume& v = *volume_;
    const int fixed = static_cast<int>(axis);
    index = std::min(index, v.dims[fixed] - 1);
    const SliceFit f = slice_fit(v.dims, v.spacing, fixed, width, height);
    const double lo = level - 0.5 * window, inv = 1.0 / std::max(window, 1e-12);
    for (std::uint32_t py = 0; py < f.ph; ++py) {
        for (std::uint32_t px = 0; px < f.pw; ++px) {
            const auto [i, j] = voxel_of_pixel(f, px, py);
            std::array<std::size_t, 3> c{};
            c[static_cast<std::size_t>(fixed)] = index;
            c[static_cast<std::size_t>(f.u)] = i;
            c[static_cast<std::size_t>(f.w)] = j;
            const double value = v.value(v.index(c[0], c[1], c[2]));
            const double g = std::isfinite(value) ? std::clamp((value - lo) * inv, 0.0, 1.0) : 0.0;  // no data: black
            const auto grey = static_cast<std::uint8_t>(std::lround(g * 255));
            std::uint8_t* d = out.rgba.data() + (std::size_t(f.y0 + py) * width + f.x0 + px) * 4;
            d[0] = d[1] = d[2] = grey;
        }
    }
    return out;
}

Pixels resize_nearest(const Pixels& image, std::uint32_t width, std::uint32_t height) {
    Pixels out{width, height, std::vector<std::uint8_t>(std::size_t{width} * height * 4)};
    if (image.width == 0 || image.height == 0) return out;
    for (std::uint32_t y = 0; y < height; ++y) {
        const std::size_t sy = std::min<std::size_t>(std::size_t{y} * image.height / height, image.height - 1);
        for (std::uint32_t x = 0; x < width; ++x) {
            const std::size_t sx = std::min<std::size_t>(std::size_t{x} * image.width / width, image.width - 1);
            std::copy_n(image.rgba.data() + (sy * image.width + sx) * 4, 4, out.rgba.data() + (std::size_t{y} * width + x) * 4);
        }
    }
    return out;
}

}  // namespace vistf::viewer
