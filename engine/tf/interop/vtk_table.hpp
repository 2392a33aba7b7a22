#pragma once
// VTK's 2-D transfer function (vtkVolumeProperty::SetTransferFunction2D, VTK >= 8.1 and
// ParaView >= 5.11): a float RGBA image whose x axis spans the data's range min..max and
// whose y axis spans gradient magnitude 0..0.25 x (max - min), clamped; VTK's GPU ray-cast
// mapper ignores the image's origin and spacing. Written as a VTK XML .vti, with a Python
// script beside it that applies it.
#include <cstdint>
#include <string>
#include <vector>

namespace vistf {

struct VtkTable2D {
    std::uint32_t width = 256, height = 256;
    std::vector<float> rgba;           ///< width x height x 4, x fastest
    double data_min = 0, data_max = 1;  ///< the x axis: the data's value range
    /// VTK 9.1 applies a 2-D table's alpha per sample, ignoring the unit distance: the table
    /// is corrected for this sample distance, which the script sets on the mapper.
    double sample_distance_mm = 1;
    /// The y axis's top, in data units per mean voxel spacing (VTK's gradient unit).
    double gradient_top() const { return 0.25 * (data_max - data_min); }
};

/// The .vti text (ASCII float data, so that any VTK reads it).
std::string write_vtk_table_vti(const VtkTable2D& t);
/// A script that applies `vti_file_name` (found beside it) to a volume: `apply(property,
/// mapper)` for any vtkVolumeProperty and its mapper (plain VTK, pyvista's actor.prop and
/// actor.mapper, ParaView's pvpython), and `python3 SCRIPT VOLUME [--screenshot PNG]`
/// renders with VTK's GPU ray caster.
std::string vtk_apply_script(const std::string& vti_file_name, const VtkTable2D& t);

}  // namespace vistf
