#pragma once
// The plain C++ ray caster that shaders/raycast.comp is tested against: the same steps in
// the same order, in float arithmetic, on the same inputs (VolumeRenderData, TfRenderData,
// RenderParams). It never skips empty space, which also checks that skipping on the GPU
// does not change the image. Multi-threaded over rows.
#include "engine/render/render_inputs.hpp"

namespace vistf {

RgbaImage render_reference(const VolumeRenderData& vol, const TfRenderData& tf, const RenderParams& p);

}  // namespace vistf
