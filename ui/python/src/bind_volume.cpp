// vistf.Volume and vistf.read_volume: the data every call takes, as the engine's Volume.
#include <filesystem>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "engine/io/volume_reader.hpp"
#include "ui/python/src/arrays.hpp"
#include "ui/python/src/bindings.hpp"
#include "ui/python/src/python_progress.hpp"

namespace py = pybind11;

namespace vistf::python {

void warn_all(const std::vector<std::string>& warnings) {
    for (const auto& w : warnings)
        if (PyErr_WarnEx(PyExc_UserWarning, w.c_str(), 1) != 0) throw py::error_already_set();  // warnings turned into errors
}

namespace {

const char* const kVolumeDoc = R"(A scalar volume on a regular grid, immutable.

Axis order: ``array`` has shape (z, y, x), x fastest in memory, as SimpleITK's
GetArrayFromImage gives it; ``dims`` and ``spacing`` are (x, y, z). ``direction`` (3 x 3, or
None) has grid axis j's direction in RAS+ as column j, and ``origin`` is the RAS+ position in
mm of voxel (0, 0, 0), as nibabel's affine gives them (``affine``).

Volume(array, spacing, origin=None, direction=None, *, frame=0, frames=1) copies ``array``
(3-D, (z, y, x); uint8, int8, uint16, int16, uint32, int32, float32 or float64); NaN and
infinite voxels are no data, as the readers treat them (a UserWarning says how many).
``frame`` and ``frames`` say which volume of a 4-D source it is. Volume.from_nibabel(img,
frame=None) takes a nibabel image with its affine.)";

const char* const kReadDoc = R"(read_volume(path, frame=None, series=None) -> Volume

Reads a volume as ``vistf info`` does: NIfTI, NRRD, MetaImage, MGH, VTK XML ImageData, SLC,
MINC, PAR/REC, a DICOM series folder or a DICOMDIR. ``frame``: of a 4-D file, the volume to
read (0-based; None: the first, with a warning). ``series``: of a DICOMDIR, the series ("N"
as ``vistf info`` lists them, or its UID). What the reader repaired or chose is in
``warnings`` and is issued as UserWarning. Raises OSError (vistf.InputError) naming the file.)";

py::object optional_axes(const Volume& v) {
    if (!v.patient_axes) return py::none();
    py::array_t<double> d({3, 3});
    auto m = d.mutable_unchecked<2>();
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) m(i, j) = (*v.patient_axes)[j][i];
    return d;
}

}  // namespace

void bind_volume(py::module_& m) {
    py::class_<Volume, std::shared_ptr<Volume>>(m, "Volume", kVolumeDoc)
        .def(py::init([](const py::object& array, const py::object& spacing, const std::optional<std::array<double, 3>>& origin,
                         const std::optional<py::array>& direction, std::int64_t frame, std::int64_t frames) {
                 if (frames < 1 || frame < 0 || frame >= frames) throw py::value_error("frame must be in 0..frames - 1 and frames >= 1");
                 if (!py::isinstance<py::array>(array)) throw py::value_error("array must be a numpy array of shape (z, y, x), got " + std::string(py::str(py::type::of(array))));
                 std::array<double, 3> xyz{};
                 try {
                     const auto values = spacing.cast<std::vector<double>>();
                     if (values.size() != 3) throw py::cast_error();
                     std::copy(values.begin(), values.end(), xyz.begin());
                 } catch (const py::cast_error&) {
                     throw py::value_error("spacing must be three lengths (x, y, z) in mm, got " + std::string(py::repr(spacing)));
                 }
                 auto v = std::make_shared<Volume>(volume_from_array(array.cast<py::array>(), xyz, origin, direction));
                 v->frame = frame;
                 v->frames = frames;
                 warn_all(v->warnings);
                 return v;
             }),
             py::arg("array"), py::arg("spacing"), py::arg("origin") = py::none(), py::arg("direction") = py::none(), py::kw_only(),
             py::arg("frame") = 0, py::arg("frames") = 1)
        .def_property_readonly("array", [](py::object self) { return volume_view(self.cast<const Volume&>(), self); },
                               "The voxels, a read-only numpy view (no copy) of shape (z, y, x).")
        .def_property_readonly("dims", [](const Volume& v) { return v.dims; }, "Grid size (x, y, z).")
        .def_property_readonly("spacing", [](const Volume& v) { return v.spacing; }, "Voxel size (x, y, z) in mm.")
        .def_property_readonly("dtype", [](const Volume& v) { return std::string(scalar_name(v.type)); }, "The stored type: u8, i16, f32, ...")
        .def_property_readonly("origin", [](const Volume& v) { return v.origin; }, "RAS+ mm of voxel (0, 0, 0), or None.")
        .def_property_readonly("direction", &optional_axes, "3 x 3, column j grid axis j's RAS+ direction, or None.")
        .def_property_readonly("source", [](const Volume& v) { return v.source; })
        .def_property_readonly("format", [](const Volume& v) { return v.format; })
        .def_property_readonly("modality", [](const Volume& v) { return v.modality; })
        .def_property_readonly("warnings", [](const Volume& v) { return v.warnings; })
        .def_property_readonly("frame", [](const Volume& v) { return v.frame; })
        .def_property_readonly("frames", [](const Volume& v) { return v.frames; })
        .def("value_range", [](const Volume& v) { const ValueRange r = value_range(v); return std::pair{r.min, r.max}; },
             "(min, max) of the finite voxel values.")
        .def("__repr__", [](const Volume& v) {
            return "<vistf.Volume " + std::to_string(v.dims[0]) + "x" + std::to_string(v.dims[1]) + "x" + std::to_string(v.dims[2]) + " " +
                   std::string(scalar_name(v.type)) + (v.source.empty() ? "" : " from " + v.source) + ">";
        });

    m.def("read_volume",
          [](const std::filesystem::path& path, std::optional<std::int64_t> frame, std::optional<std::string> series, py::object progress) {
              auto volume = run_released(progress, [&](const Progress& p) {
                  io::ReadOptions options;
                  options.progress = &p;
                  if (frame) options.frame = *frame;
                  if (series) options.series = *series;
                  return std::make_shared<Volume>(io::read_volume(path, options));
              });
              warn_all(volume->warnings);
              return volume;
          },
          py::arg("path"), py::kw_only(), py::arg("frame") = py::none(), py::arg("series") = py::none(), py::arg("progress") = py::none(), kReadDoc);
}

}  // namespace vistf::python
