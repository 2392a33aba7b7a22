#pragma once
// What `vistf cluster` and `vistf structures` make of a clustering besides the session file,
// for every front end: the pictures beside SESSION.json, and one view of the volume rendered
// through a label hook (the overview, a structures picture).
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "compute/cluster/two_level.hpp"
#include "engine/gpu/context.hpp"
#include "engine/render/camera.hpp"
#include "engine/render/render_inputs.hpp"

namespace vistf {

/// The pictures `vistf cluster` writes beside SESSION.json, each with the suffix that replaces
/// SESSION.json's ".json", in this order: "_umatrix.png", "_som.png", "_legend.png" (the SOM
/// level's pictures, titled with `session_name`, SESSION.json's file name) and
/// "_som_convergence.png" (quantisation error per epoch). `m` is the SOM's side.
std::vector<std::pair<std::string, RgbaImage>> session_pictures(const ClusterResult& result, int m, const std::string& session_name);

/// `volume` rendered at `size` (width, height) from `camera`, with default RenderSettings
/// otherwise, through the label hook `make_hook(step)` gives for the settings' step.
RgbaImage render_label_view(const gpu::Context& ctx, const Volume& volume, const std::function<LabelHook(double step)>& make_hook,
                            std::array<std::uint32_t, 2> size, const CameraSpec& camera);

}  // namespace vistf
