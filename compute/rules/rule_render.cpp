#include "compute/rules/rule_render.hpp"

#include "compute/rules/rule_tf.hpp"
#include "engine/render/gpu_renderer.hpp"
#include "engine/render/image_io.hpp"
#include "engine/util/errors.hpp"

namespace vistf {

TransferFunction intensity_gradient_tf() {
    TransferFunction tf;
    tf.intensity_bins = 64;
    tf.gradient_bins = 32;
    tf.rgba.resize(tf.bin_count());
    for (std::uint32_t g = 0; g < tf.gradient_bins; ++g)
        for (std::uint32_t i = 0; i < tf.intensity_bins; ++i) {
            const float x = static_cast<float>(i) / static_cast<float>(tf.intensity_bins - 1), y = static_cast<float>(g) / static_cast<float>(tf.gradient_bins - 1);
            tf.rgba[i + tf.intensity_bins * g] = {0.95f, 0.85f, 0.75f, 0.25f * x * y};
        }
    tf.provenance = {{"method", "rule-enhanced default: opacity 0.25 x int x gmag"}};
    return tf;
}

void validate(const Enhancement& e) {
    if (!(e.k >= 0 && e.k <= 100)) throw InvalidParameter("k", e.k, "[0, 100]");
    if (!(e.context >= 0 && e.context <= 1)) throw InvalidParameter("context", e.context, "[0, 1]");
}

EnhancedRenders render_enhanced(const gpu::Context& ctx, const Volume& volume, const TransferFunction& tf, const std::vector<std::uint8_t>& refined,
                                const Enhancement& enhancement, const RenderSettings& settings, const CameraSpec& camera) {
    validate(enhancement);
    VolumeRenderData vol = prepare_volume(volume);  // the host's preparation, once for both renderings
    EnhancedRenders r;
    r.plain = render_view(ctx, vol, tf, settings, camera);
    vol.opacity_multiplier = enhancement_multiplier(refined, enhancement.k, enhancement.context);
    r.enhanced = render_view(ctx, vol, tf, settings, camera);
    r.sheet = labelled_sheet({r.plain, r.enhanced}, 2, {"default opacity", "enhanced (eq. 5.3)"});
    return r;
}

}  // namespace vistf
