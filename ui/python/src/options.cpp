#include "ui/python/src/options.hpp"

namespace py = pybind11;

namespace vistf::python {

int views_argument(const py::object& views) {
    if (py::isinstance<py::str>(views)) {
        if (views.cast<std::string>() == "all6") return 6;
        throw py::value_error("views must be \"all6\" or a count in 1..1000, got \"" + views.cast<std::string>() + "\"");
    }
    if (!py::isinstance<py::int_>(views)) throw py::value_error("views must be \"all6\" or a count in 1..1000");
    return views.cast<int>();
}

double auto_or_number(const py::object& value, const char* keyword, double automatic, double lo, double hi) {
    if (py::isinstance<py::str>(value)) {
        if (value.cast<std::string>() == "auto") return automatic;
    } else if (py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value)) {
        const double v = value.cast<double>();
        if (v >= lo && v <= hi) return v;
    }
    throw py::value_error(std::string(keyword) + " must be \"auto\" or a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                          std::string(py::repr(value)));
}

}  // namespace vistf::python
