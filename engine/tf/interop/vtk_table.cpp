#include "engine/tf/interop/vtk_table.hpp"

#include <cstdio>

#include "engine/util/text.hpp"

namespace vistf {

namespace {
std::string number(double v) { return text::format_g(v, 9); }
// A Python string literal of `text`: quotes, backslashes and control bytes escaped.
std::string python_string(const std::string& text) {
    std::string out = "\"";
    for (unsigned char c : text) {
        if (c == '"' || c == '\\') out += std::string("\\") + char(c);
        else if (c < 0x20 || c == 0x7f) {
            char b[8];
            std::snprintf(b, sizeof b, "\\x%02x", c);
            out += b;
        } else out += char(c);
    }
    return out + "\"";
}

}  // namespace

std::string write_vtk_table_vti(const VtkTable2D& t) {
    const std::string extent = "0 " + std::to_string(t.width - 1) + " 0 " + std::to_string(t.height - 1) + " 0 0";
    std::string s = "<?xml version=\"1.0\"?>\n<!-- vistf 2-D transfer function for vtkVolumeProperty::SetTransferFunction2D: x spans the data range " +
                    number(t.data_min) + " .. " + number(t.data_max) + ", y gradient magnitude 0 .. " + number(t.gradient_top()) +
                    " (data units per mean voxel spacing, VTK's); alpha per sample of " + number(t.sample_distance_mm) + " mm -->\n";
    s += "<VTKFile type=\"ImageData\" version=\"0.1\" byte_order=\"LittleEndian\">\n";
    s += "  <ImageData WholeExtent=\"" + extent + "\" Origin=\"0 0 0\" Spacing=\"1 1 1\">\n";
    s += "    <Piece Extent=\"" + extent + "\">\n      <PointData Scalars=\"rgba\">\n";
    s += "        <DataArray type=\"Float32\" Name=\"rgba\" NumberOfComponents=\"4\" format=\"ascii\">\n";
    for (std::size_t k = 0; k < t.rgba.size(); ++k) {
        char b[24];
        std::snprintf(b, sizeof b, "%.7g", t.rgba[k]);
        s += b;
        s += (k % 16 == 15) ? "\n" : " ";
    }
    s += "\n        </DataArray>\n      </PointData>\n      <CellData/>\n    </Piece>\n  </ImageData>\n</VTKFile>\n";
    return s;
}

std::string vtk_apply_script(const std::string& vti_file_name, const VtkTable2D& t) {
    std::string s = R"(#!/usr/bin/env python3
"""Applies a vistf 2-D transfer function (written by `vistf tf export --to vtk`) with VTK.

The table is the .vti named below (TABLE), beside this script: a float RGBA image for
vtkVolumeProperty.SetTransferFunction2D. VTK's GPU ray-cast mapper reads its x axis over the
volume's scalar range and its y axis over gradient magnitude 0 .. 0.25 x that range; the
table was resampled for DATA_RANGE, so use it on the volume it was exported for.

  python3 SCRIPT VOLUME [--screenshot OUT.png]   render with VTK (plain VTK, or pvpython)
  apply(volume_property, mapper)                  any vtkVolumeProperty and its mapper: plain
                                                  VTK, pyvista (actor.prop, actor.mapper),
                                                  ParaView's pvpython
"""
import os
import sys

try:
    import vtkmodules.all as vtk
except ImportError:
    import vtk

TABLE = os.path.join(os.path.dirname(os.path.abspath(__file__)), @VTI@)
DATA_RANGE = (@MIN@, @MAX@)
GRADIENT_TOP = @GTOP@  # data units per mean voxel spacing, as VTK measures the gradient
# VTK applies a 2-D table's alpha per sample (it ignores the unit distance), so the table was
# corrected for this sample distance: the mapper must step by it.
SAMPLE_DISTANCE_MM = @DIST@


def load_table(path=TABLE):
    reader = vtk.vtkXMLImageDataReader()
    reader.SetFileName(path)
    reader.Update()
    return reader.GetOutput()


def apply(volume_property, mapper=None, path=TABLE):
    """Puts the 2-D transfer function on `volume_property` (shading off) and, given its
    mapper, the sample distance the table's opacities are for."""
    volume_property.SetTransferFunctionMode(vtk.vtkVolumeProperty.TF_2D)
    volume_property.SetTransferFunction2D(load_table(path))
    volume_property.SetInterpolationTypeToLinear()
    volume_property.ShadeOff()
    if mapper is not None:
        mapper.SetAutoAdjustSampleDistances(False)
        mapper.SetSampleDistance(SAMPLE_DISTANCE_MM)
    return volume_property


def read_volume(path):
    lower = path.lower()
    if lower.endswith((".nii", ".nii.gz")):
        reader = vtk.vtkNIFTIImageReader()
    elif lower.endswith(".nrrd") or lower.endswith(".nhdr"):
        reader = vtk.vtkNrrdReader()
    elif lower.endswith((".mha", ".mhd")):
        reader = vtk.vtkMetaImageReader()
    elif lower.endswith(".vti"):
        reader = vtk.vtkXMLImageDataReader()
    else:
        sys.exit("unknown volume format: " + path)
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    if image is None or image.GetNumberOfPoints() == 0 or image.GetPointData().GetScalars() is None:
        sys.exit("VTK could not read a volume from " + path)
    return image


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) >= 2 else 2
    if "--screenshot" in argv and argv.index("--screenshot") + 1 >= len(argv):
        sys.exit("--screenshot needs a PNG file name")
    image = read_volume(argv[1])
    lo, hi = image.GetScalarRange()
    span = DATA_RANGE[1] - DATA_RANGE[0]
    if abs(lo - DATA_RANGE[0]) > 0.01 * span or abs(hi - DATA_RANGE[1]) > 0.01 * span:
        # VTK stretches the table's x axis over this volume's range, not the one it was made for.
        print("warning: %s spans %g .. %g; the table was made for %g .. %g" % (argv[1], lo, hi, DATA_RANGE[0], DATA_RANGE[1]), file=sys.stderr)
    mapper = vtk.vtkGPUVolumeRayCastMapper()
    mapper.SetInputData(image)
    volume = vtk.vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(apply(vtk.vtkVolumeProperty(), mapper))
    renderer = vtk.vtkRenderer()
    renderer.AddVolume(volume)
    renderer.ResetCamera()
    window = vtk.vtkRenderWindow()
    window.AddRenderer(renderer)
    window.SetSize(512, 512)
    if "--screenshot" in argv:
        window.SetOffScreenRendering(1)
        window.Render()
        grab = vtk.vtkWindowToImageFilter()
        grab.SetInput(window)
        writer = vtk.vtkPNGWriter()
        writer.SetFileName(argv[argv.index("--screenshot") + 1])
        writer.SetInputConnection(grab.GetOutputPort())
        writer.Write()
        return 0
    interactor = vtk.vtkRenderWindowInteractor()
    interactor.SetRenderWindow(window)
    window.Render()
    interactor.Start()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
)";
    // Each key once, searching on after what was put in (a file name may hold a key).
    auto replace = [&](const std::string& key, const std::string& value) {
        for (std::size_t p = s.find(key); p != std::string::npos; p = s.find(key, p + value.size())) s.replace(p, key.size(), value);
    };
    replace("@MIN@", number(t.data_min));
    replace("@MAX@", number(t.data_max));
    replace("@GTOP@", number(t.gradient_top()));
    replace("@DIST@", number(t.sample_distance_mm));
    replace("@VTI@", python_string(vti_file_name));  // last: a name may hold the other keys
    return s;
}

}  // namespace vistf
