#pragma once
// Mouse gestures on the 3-D view turned into camera changes, as volume viewers do it: drag
// with the left button to orbit, with the right button (or the wheel) to zoom, with the middle
// button (or shift + left) to pan. Pure arithmetic on CameraSpec, so tests drive it directly.
#include "engine/render/camera.hpp"

namespace vistf::viewer {

/// Degrees of orbit per pixel dragged.
inline constexpr double kOrbitDegreesPerPixel = 0.4;

/// Orbits by a drag of (dx, dy) pixels: right turns the volume right, down tilts the camera up.
/// An axis view becomes the equivalent orbit camera first.
void orbit(CameraSpec& camera, double dx, double dy);
/// Zooms by `steps` (wheel notches; positive magnifies), 1.15x per step, within [0.1, 50].
void zoom(CameraSpec& camera, double steps);
/// Pans by a drag of (dx, dy) pixels in a view `view_height` pixels high.
void pan(CameraSpec& camera, double dx, double dy, double view_height);
/// The orbit camera looking from the same side as `view` ("+x" ... "-z").
CameraSpec orbit_equivalent(const CameraSpec& camera);

}  // namespace vistf::viewer
