#pragma once
// Cameras around a volume centred at the origin of its physical (mm) frame, whose box is
// [-extent/2, extent/2]. Directions are named in the display frame (view_frame.hpp: the
// patient's axes when the file has them, else the grid's), whose up is +z. An orbit camera
// sits at azimuth A (degrees, about +z, 0 = on +x, 90 = on +y) and elevation E (degrees
// above the xy plane), looking at the centre. The six axis views put the camera on that
// side of the volume, looking at the centre: "+x" looks from +x towards -x. Views along z
// use +y as up.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "engine/render/view_frame.hpp"

namespace vistf {

using Vec3 = std::array<double, 3>;

struct CameraSpec {
    double azimuth_deg = 30;
    double elevation_deg = 20;
    /// Eye distance in bounding-sphere radii; 0: close enough that the sphere just fits.
    double distance = 0;
    double fov_deg = 30;  ///< vertical field of view (perspective)
    bool orthographic = false;
    std::optional<std::string> axis_view;  ///< "+x" ... "-z" overrides azimuth/elevation
    /// Magnification of the image (1: the volume just fits): the field narrows by this factor.
    double zoom = 1;
    /// Shift of the point looked at, in bounding-sphere radii along the image's right and up.
    std::array<double, 2> pan{0, 0};
    /// How the grid faces the viewer (default: the grid's own axes, +z up).
    ViewFrame frame;
};

struct Camera {
    Vec3 eye, forward, right, up;
    bool orthographic = false;
    /// Perspective: tan(fov/2). Orthographic: half the view height in mm.
    double half_extent = 0;
};

/// The six axis view names, in contact-sheet order.
const std::vector<std::string>& axis_view_names();
bool is_axis_view(const std::string& name);
/// A camera a user asked for: the view's name, azimuth [-360, 360], elevation [-90, 90],
/// distance 0 or [1.01, 1000] radii, fov [1, 150] degrees; throws naming the parameter. (The
/// viewer's orbit is not checked: its azimuth runs on.)
void validate(const CameraSpec& camera);

/// `extent_mm` is the volume's physical size; throws UsageError for an unknown view.
Camera make_camera(const CameraSpec& spec, const Vec3& extent_mm);

}  // namespace vistf
