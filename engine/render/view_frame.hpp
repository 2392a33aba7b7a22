#pragma once
// How a volume's grid is turned to face the viewer. Views and the orbit camera
// (camera.hpp) are named in a display frame: +x the patient's right, +y anterior, +z up
// (superior), so "+y" looks at the face with the head up, as radiology viewers show it.
// A file's orientation (Volume::patient_axes) says which grid axis is which; each grid axis
// shows as the patient axis nearest to it (an oblique scan is turned by whole axes, never
// resampled). Without an orientation the grid's own axes are shown (+z up); --up names the
// grid axis that is up, and --flip mirrors a grid axis (for left-handed data).
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "engine/volume/patient_axes.hpp"

namespace vistf {

struct ViewFrame {
    /// Display axis k shows grid axis axis[k], in the direction sign[k].
    std::array<int, 3> axis{0, 1, 2};
    std::array<int, 3> sign{1, 1, 1};
    std::string convention = "grid axes (+z up)";  ///< what the frame came from, for reports

    /// A display-frame vector in grid (mm) coordinates.
    std::array<double, 3> to_grid(const std::array<double, 3>& d) const;
    bool mirrored() const { return sign[0] * sign[1] * sign[2] * permutation_sign() < 0; }
    int permutation_sign() const;
};

struct ViewFrameOptions {
    std::optional<std::string> up;  ///< "+x" ... "-z": the grid axis shown up
    std::vector<char> flip;         ///< grid axes to mirror: 'x', 'y', 'z'
};

/// Checks --up (one of +x -x +y -y +z -z) and --flip (x, y or z, repeatable; or a list
/// "x,z"); throws UsageError naming the option.
ViewFrameOptions parse_view_frame_options(const std::optional<std::string>& up, const std::vector<std::string>& flips);

/// The frame for a volume with `axes` (nullopt: none in the file) under `options`.
ViewFrame view_frame(const std::optional<PatientAxes>& axes, const ViewFrameOptions& options = {});

}  // namespace vistf
