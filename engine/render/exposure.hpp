#pragma once
// Display exposure: what turns a rendering into the picture a person looks at. The ray caster
// composites over a transparent background; here the premultiplied colour is scaled by a gain
// (clipped at white), then laid over the background. The TF, the opacities and the D_JS that
// auto-tf reports are untouched: only the display brightness changes.
//
// Why: visibility-optimised TFs spread small opacities over many bins, so rays rarely
// saturate and the accumulated colour is dim over black (mean foreground luma 60-70 of 255).
// The automatic gain meters the image as a camera would (its rule: exposure.cpp).
#include <array>
#include <vector>

#include "engine/render/render_inputs.hpp"

namespace vistf {

struct ExposureStats {
    double gain = 1;                 ///< applied to the premultiplied colour
    double foreground_fraction = 0;  ///< pixels with accumulated opacity >= kForegroundAlpha
    double foreground_luma = 0;      ///< mean luma (0..255) of the displayed foreground pixels
};

/// Opacity from which a pixel gets the whole gain and counts as foreground in the statistics.
inline constexpr float kForegroundAlpha = 1.0f / 16.0f;
/// Below this opacity a pixel is haze and shown as rendered (gain 1); between the two the gain
/// fades in smoothly. A ray this transparent is a veil (the air of a CT, an MR's noise floor,
/// the thin slab faces of a series), not a structure: lifted, it hid what lies behind it.
inline constexpr float kHazeAlpha = 1.0f / 64.0f;
/// The automatic gain never exceeds this (a nearly empty image stays dark, not noise).
inline constexpr double kMaxAutoGain = 16.0;
/// Pixels brighter than this grey (of 255, over black) are the ones the measure counts.
inline constexpr double kVisibleGrey = 8.0;
/// What the automatic gain aims for: the mean luma (of 255) of the displayed foreground.
inline constexpr double kTargetLuma = 115.0;

/// The automatic gain for `images` (rendered over a transparent background) taken together.
double automatic_gain(const std::vector<RgbaImage>& images);

/// Scales each image's colour by `gain` (0: automatic_gain of all of them, so a sheet of views
/// shares one exposure), rolls its luma off softly towards 1 (hue and saturation kept) and
/// composites over `background`. Returns what was done. Gain 1 is the rendering as it is.
ExposureStats expose(std::vector<RgbaImage>& images, double gain, const std::array<float, 4>& background);

/// `s` with a transparent background: what to render with so that `expose` can finish the
/// picture (it composites the background itself).
inline RenderSettings for_exposure(RenderSettings s) {
    s.background = {0, 0, 0, 0};
    return s;
}

/// Mean BT.601 luma (0..255) of the pixels brighter than kVisibleGrey: the legibility measure,
/// and what the automatic gain meters.
double foreground_luma(const std::vector<RgbaImage>& displayed);

}  // namespace vistf
