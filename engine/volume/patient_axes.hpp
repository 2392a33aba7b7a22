#pragma once
// The patient direction of a volume's grid axes (Volume::patient_axes), as readers build it.
#include <array>
#include <optional>

namespace vistf {

using PatientAxes = std::array<std::array<double, 3>, 3>;  ///< per grid axis, its RAS+ direction

/// `columns` (grid axis j's direction, any length) scaled to unit length; nullopt when one is
/// zero or not finite, or the three are nearly dependent (no orientation, rather than a wrong one).
std::optional<PatientAxes> normalized_axes(PatientAxes columns);

/// `columns` given in a space whose x and y point the other way (DICOM's and NRRD's LPS),
/// flipped into RAS+: x and y components negated.
PatientAxes lps_to_ras(PatientAxes columns);

}  // namespace vistf
