#include "engine/render/camera.hpp"

#include <algorithm>
#include <cmath>

#include "engine/util/errors.hpp"

namespace vistf {

namespace {

Vec3 cross(const Vec3& a, const Vec3& b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
Vec3 normalized(const Vec3& v) {
    const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    return {v[0] / n, v[1] / n, v[2] / n};
}

}  // namespace

const std::vector<std::string>& axis_view_names() {
    static const std::vector<std::string> names{"+x", "-x", "+y", "-y", "+z", "-z"};
    return names;
}

bool is_axis_view(const std::string& name) {
    const auto& n = axis_view_names();
    return std::find(n.begin(), n.end(), name) != n.end();
}

void validate(const CameraSpec& c) {
    if (c.axis_view && !is_axis_view(*c.axis_view))
        throw OptionError("{view} must be +x, -x, +y, -y, +z or -z, got \"" + literal_in_option_words(*c.axis_view) + "\"");
    if (!(c.azimuth_deg >= -360 && c.azimuth_deg <= 360)) throw InvalidParameter("azimuth", c.azimuth_deg, "[-360, 360] degrees");
    if (!(c.elevation_deg >= -90 && c.elevation_deg <= 90)) throw InvalidParameter("elevation", c.elevation_deg, "[-90, 90] degrees");
    if (!(c.distance == 0 || (c.distance >= 1.01 && c.distance <= 1000))) throw InvalidParameter("distance", c.distance, "0 or [1.01, 1000] radii");
    if (!(c.fov_deg >= 1 && c.fov_deg <= 150)) throw InvalidParameter("fov", c.fov_deg, "[1, 150] degrees");
}

Camera make_camera(const CameraSpec& spec, const Vec3& extent_mm) {
    const double radius = 0.5 * std::sqrt(extent_mm[0] * extent_mm[0] + extent_mm[1] * extent_mm[1] + extent_mm[2] * extent_mm[2]);
    Vec3 dir;  // from the centre to the eye
    Vec3 world_up{0, 0, 1};
    if (spec.axis_view) {
        const std::string& v = *spec.axis_view;
        if (!is_axis_view(v)) throw UsageError("unknown view \"" + v + "\" (use +x -x +y -y +z -z)");
        const int axis = v[1] - 'x';
        const double sign = v[0] == '+' ? 1.0 : -1.0;
        dir = {0, 0, 0};
        dir[axis] = sign;
        if (axis == 2) world_up = {0, 1, 0};
    } else {
        const double az = spec.azimuth_deg * M_PI / 180, el = spec.elevation_deg * M_PI / 180;
        dir = {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
        if (std::fabs(std::sin(el)) > 0.999) world_up = {0, 1, 0};
    }
    Camera c;
    c.orthographic = spec.orthographic;
    const double half_fov = 0.5 * spec.fov_deg * M_PI / 180;
    const double distance = (spec.distance > 0 ? spec.distance : 1.02 / std::sin(half_fov)) * radius;
    c.eye = {dir[0] * distance, dir[1] * distance, dir[2] * distance};
    c.forward = {-dir[0], -dir[1], -dir[2]};
    c.right = normalized(cross(c.forward, world_up));
    c.up = cross(c.right, c.forward);
    c.half_extent = (spec.orthographic ? radius * 1.02 : std::tan(half_fov)) / std::max(spec.zoom, 1e-6);
    for (int k = 0; k < 3; ++k) c.eye[k] += (c.right[k] * spec.pan[0] + c.up[k] * spec.pan[1]) * radius;
    // Named in the display frame; the renderer works in the grid's. A mirrored frame maps
    // right as well, so the image is mirrored with it.
    c.eye = spec.frame.to_grid(c.eye);
    c.forward = spec.frame.to_grid(c.forward);
    c.right = spec.frame.to_grid(c.right);
    c.up = spec.frame.to_grid(c.up);
    return c;
}

}  // namespace vistf
