#include "ui/viewer/camera_control.hpp"

#include <algorithm>
#include <cmath>

namespace vistf::viewer {

CameraSpec orbit_equivalent(const CameraSpec& camera) {
    CameraSpec c = camera;
    if (!c.axis_view) return c;
    const std::string v = *c.axis_view;
    c.axis_view.reset();
    const double sign = v[0] == '+' ? 1 : -1;
    switch (v[1]) {
        case 'x': c.azimuth_deg = sign > 0 ? 0 : 180, c.elevation_deg = 0; break;
        case 'y': c.azimuth_deg = sign > 0 ? 90 : -90, c.elevation_deg = 0; break;
        default: c.azimuth_deg = -90, c.elevation_deg = sign > 0 ? 87 : -87; break;  // as near the pole as orbit() goes
    }
    return c;
}

void orbit(CameraSpec& camera, double dx, double dy) {
    camera = orbit_equivalent(camera);
    double az = camera.azimuth_deg - dx * kOrbitDegreesPerPixel;
    double wrapped = std::fmod(az + 180.0, 360.0);  // into [-180, 180)
    if (wrapped < 0) wrapped += 360.0;
    camera.azimuth_deg = wrapped - 180.0;
    // Short of the poles, where make_camera switches its up direction to +y.
    camera.elevation_deg = std::clamp(camera.elevation_deg + dy * kOrbitDegreesPerPixel, -87.0, 87.0);
}

void zoom(CameraSpec& camera, double steps) { camera.zoom = std::clamp(camera.zoom * std::pow(1.15, steps), 0.1, 50.0); }

void pan(CameraSpec& camera, double dx, double dy, double view_height) {
    if (view_height <= 0) return;
    // The image is about 2 radii high at zoom 1: a drag across it moves the volume across it.
    const double radii_per_pixel = 2.0 / (view_height * camera.zoom);
    camera.pan[0] -= dx * radii_per_pixel;
    camera.pan[1] += dy * radii_per_pixel;
}

}  // namespace vistf::viewer
