#pragma once
// Renderings of the rule-enhanced TF: the default opacity o_d and the enhanced one
// o_e = o_d (1 + k log(n_fs + 1)) (eq. 5.3) through the renderer's multiplier hook.
// Default o_d: a 2-D TF whose opacity is 0.25 x (normalised intensity) x (normalised gradient
// magnitude), warm grey; or any TF the caller gives.
#include <cstdint>
#include <optional>
#include <vector>

#include "engine/gpu/context.hpp"
#include "engine/render/camera.hpp"
#include "engine/render/render_inputs.hpp"
#include "engine/tf/transfer_function.hpp"
#include "engine/volume/volume.hpp"

namespace vistf {

/// The default o_d.
TransferFunction intensity_gradient_tf();

/// The enhanced opacity o_e = o_d (1 + k log(n_fs + 1)) (eq. 5.3), o_d x context outside the target.
struct Enhancement {
    double k = 1.0;         ///< --k, [0, 100]
    double context = 0.25;  ///< --context, [0, 1]
};
/// Throws InvalidParameter naming k or context.
void validate(const Enhancement& e);

/// The default and the enhanced opacity from one camera, and both side by side labelled:
/// `rules apply --render`.
struct EnhancedRenders {
    RgbaImage plain, enhanced, sheet;
};
EnhancedRenders render_enhanced(const gpu::Context& ctx, const Volume& volume, const TransferFunction& tf, const std::vector<std::uint8_t>& refined,
                                const Enhancement& enhancement, const RenderSettings& settings, const CameraSpec& camera);

}  // namespace vistf
