#include "ui/python/src/arrays.hpp"

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "engine/volume/no_data.hpp"
#include "engine/volume/patient_axes.hpp"

namespace py = pybind11;

namespace vistf::python {

namespace {

// By kind and size, in either byte order (nibabel gives big-endian arrays of big-endian files).
std::optional<ScalarType> scalar_type_of(const py::dtype& d) {
    const char kind = d.kind();
    const auto size = d.itemsize();
    if (kind == 'u') return size == 1 ? ScalarType::u8 : size == 2 ? ScalarType::u16 : size == 4 ? std::optional(ScalarType::u32) : std::nullopt;
    if (kind == 'i') return size == 1 ? ScalarType::i8 : size == 2 ? ScalarType::i16 : size == 4 ? std::optional(ScalarType::i32) : std::nullopt;
    if (kind == 'f') return size == 4 ? ScalarType::f32 : size == 8 ? std::optional(ScalarType::f64) : std::nullopt;
    return std::nullopt;
}

py::dtype dtype_of(ScalarType t) {
    switch (t) {
        case ScalarType::u8: return py::dtype::of<std::uint8_t>();
        case ScalarType::i8: return py::dtype::of<std::int8_t>();
        case ScalarType::u16: return py::dtype::of<std::uint16_t>();
        case ScalarType::i16: return py::dtype::of<std::int16_t>();
        case ScalarType::u32: return py::dtype::of<std::uint32_t>();
        case ScalarType::i32: return py::dtype::of<std::int32_t>();
        case ScalarType::f32: return py::dtype::of<float>();
        case ScalarType::f64: return py::dtype::of<double>();
    }
    return py::dtype::of<std::uint8_t>();
}

}  // namespace

Volume volume_from_array(const py::array& array, const std::array<double, 3>& spacing, const std::optional<std::array<double, 3>>& origin,
                         const std::optional<py::array>& direction) {
    if (array.ndim() != 3) throw py::value_error("array must be 3-D, shape (z, y, x); got " + std::to_string(array.ndim()) + " dimensions");
    const auto type = scalar_type_of(array.dtype());
    if (!type) throw py::value_error("array's dtype " + std::string(py::str(array.dtype())) + " is not one vistf reads (uint8, int8, uint16, int16, uint32, int32, float32, float64)");
    for (int k = 0; k < 3; ++k)
        if (array.shape(k) < 1) throw py::value_error("array must not be empty; its shape is (" + std::to_string(array.shape(0)) + ", " + std::to_string(array.shape(1)) + ", " + std::to_string(array.shape(2)) + ")");
    for (const double s : spacing)
        if (!(std::isfinite(s) && s > 0)) throw py::value_error("spacing must be three finite lengths > 0 (x, y, z in mm), got " + std::to_string(s));
    Volume v;
    v.dims = {static_cast<std::size_t>(array.shape(2)), static_cast<std::size_t>(array.shape(1)), static_cast<std::size_t>(array.shape(0))};
    v.spacing = spacing;
    v.type = *type;
    v.format = "numpy";
    v.data.resize(v.byte_count());
    // C order makes (z, y, x) the engine's x-fastest layout; any other strides are copied so.
    const py::array native = array.dtype().attr("isnative").cast<bool>() ? array : py::array(array.attr("astype")(array.dtype().attr("newbyteorder")("=")));
    const auto contiguous = py::array::ensure(native, py::array::c_style);
    std::memcpy(v.data.data(), contiguous.data(), v.data.size());
    if (direction) {
        const auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(*direction);
        if (!d || d.ndim() != 2 || d.shape(0) != 3 || d.shape(1) != 3) throw py::value_error("direction must be a 3 x 3 matrix whose column j is grid axis j's RAS+ direction");
        PatientAxes columns{};
        for (int j = 0; j < 3; ++j)
            for (int i = 0; i < 3; ++i) columns[j][i] = d.at(i, j);
        v.patient_axes = normalized_axes(columns);
        if (!v.patient_axes) throw py::value_error("direction's columns must be finite, non-zero and independent");
    }
    // NaN and infinite voxels are "no data", as every reader treats them (engine/io/payload.cpp).
    if (const std::size_t bad = count_no_data(v)) {
        if (bad == v.voxel_count()) throw py::value_error("array: every voxel is NaN or infinite: there is no data to show");
        v.warnings.push_back("array: " + std::to_string(bad) + " voxels are NaN or infinite: treated as no data (transparent, left out of statistics, histograms and features)");
    }
    if (origin) {
        if (!v.patient_axes) throw py::value_error("origin needs direction: the position of voxel 0 means something only in an oriented grid");
        for (const double o : *origin)
            if (!std::isfinite(o)) throw py::value_error("origin must be finite");
        v.origin = origin;
    }
    return v;
}

py::array volume_view(const Volume& v, py::handle owner) {
    const auto size = static_cast<py::ssize_t>(scalar_size(v.type));
    const std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(v.dims[2]), static_cast<py::ssize_t>(v.dims[1]), static_cast<py::ssize_t>(v.dims[0])};
    const std::vector<py::ssize_t> strides{size * shape[1] * shape[2], size * shape[2], size};
    py::array view(dtype_of(v.type), shape, strides, v.data.data(), owner);
    // A Volume is immutable: the calls it is passed to (and their worker threads) read it as given.
    view.attr("setflags")(py::arg("write") = false);
    return view;
}

py::array image_array(const RgbaImage& image) {
    auto* pixels = new std::vector<std::uint8_t>(image.to_rgba8());
    const py::capsule owner(pixels, [](void* p) { delete static_cast<std::vector<std::uint8_t>*>(p); });
    return py::array_t<std::uint8_t>({static_cast<py::ssize_t>(image.height), static_cast<py::ssize_t>(image.width), py::ssize_t{4}}, pixels->data(), owner);
}

RgbaImage image_from_array(const py::array& array, const char* argument) {
    const auto a = py::array_t<std::uint8_t, py::array::c_style>::ensure(array);
    if (!a || array.dtype().kind() != 'u' || array.dtype().itemsize() != 1 || a.ndim() != 3 || a.shape(2) != 4)
        throw py::value_error(std::string(argument) + " must be a (height, width, 4) uint8 RGBA array");
    RgbaImage image;
    image.height = static_cast<std::uint32_t>(a.shape(0));
    image.width = static_cast<std::uint32_t>(a.shape(1));
    image.rgba.resize(static_cast<std::size_t>(a.size()));
    const std::uint8_t* p = a.data();
    for (std::size_t i = 0; i < image.rgba.size(); ++i) image.rgba[i] = static_cast<float>(p[i]) / 255.0f;
    return image;
}

}  // namespace vistf::python
