// vistf.TransferFunction: vistf's TF file (README, "TF file format"), loaded, saved, inspected.
#include <cstring>
#include <filesystem>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "engine/tf/presets.hpp"
#include "engine/tf/transfer_function.hpp"
#include "ui/python/src/bindings.hpp"
#include "ui/python/src/method_args.hpp"

namespace py = pybind11;

namespace vistf::python {

namespace {

const char* const kTfDoc = R"(A transfer function: RGBA per bin of intensity (1-D) or of intensity x gradient
magnitude (2-D), as vistf's TF.json holds it. ``rgba`` has shape (gradient_bins,
intensity_bins, 4). Load one with TransferFunction.load(path) or TransferFunction.preset(name,
volume); auto_tf returns one.)";

py::object json_to_python(const nlohmann::json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

}  // namespace

void bind_tf(py::module_& m) {
    py::class_<TransferFunction, std::shared_ptr<TransferFunction>>(m, "TransferFunction", kTfDoc)
        .def_static("load", [](const std::filesystem::path& path) { return std::make_shared<TransferFunction>(load_transfer_function(path)); },
                    py::arg("path"), "Reads a TF.json; ValueError naming the file for a malformed one, OSError for a missing one.")
        .def_static("preset", [](const std::string& name, const Volume& volume, const std::string& units) {
                        const TfChoice choice = parse_keywords([&] { return choose_tf(name); });
                        if (choice.preset.empty()) throw py::value_error("name must be a preset (" + [] { std::string s; for (const auto& p : preset_names()) s += (s.empty() ? "" : ", ") + p; return s; }() + "), got \"" + name + "\"");
                        const TfUnits u = parse_keywords([&] { return parse_tf_units(units); });
                        auto tf = std::make_shared<TransferFunction>(choice.for_volume(volume, u));
                        warn_all(tf_fit_warnings(choice, *tf, volume, volume.source.empty() ? "the volume" : volume.source, u));
                        return tf;
                    },
                    py::arg("name"), py::arg("volume"), py::arg("units") = "auto",
                    "A preset (ct-bone, mr-brain, ...) fitted to `volume` as `vistf render --tf NAME --tf-units UNITS` fits it.")
        .def("save", [](const TransferFunction& tf, const std::filesystem::path& path) { save_transfer_function(path, tf); }, py::arg("path"),
             "Writes the TF.json atomically.")
        .def("to_json", [](const TransferFunction& tf) { return to_json(tf).dump(); }, "The TF.json text.")
        .def_property_readonly("intensity_bins", [](const TransferFunction& tf) { return tf.intensity_bins; })
        .def_property_readonly("gradient_bins", [](const TransferFunction& tf) { return tf.gradient_bins; })
        .def_property_readonly("is_2d", &TransferFunction::is_2d)
        .def_property_readonly("rgba", [](const TransferFunction& tf) {
            py::array_t<float> a({static_cast<py::ssize_t>(tf.gradient_bins), static_cast<py::ssize_t>(tf.intensity_bins), py::ssize_t{4}});
            std::memcpy(a.mutable_data(), tf.rgba.data(), tf.rgba.size() * sizeof(tf.rgba[0]));
            return a;
        }, "A copy of the table, shape (gradient_bins, intensity_bins, 4), values in [0, 1].")
        .def_property_readonly("intensity_domain", [](const TransferFunction& tf) { return tf.intensity_domain; }, "(lo, hi) in data units, or None: the volume's range.")
        .def_property_readonly("gradient_max", [](const TransferFunction& tf) { return tf.gradient_max; }, "Data units per mm, or None: the volume's robust maximum.")
        .def_property_readonly("provenance", [](const TransferFunction& tf) { return json_to_python(tf.provenance); }, "Which method and parameters made it (a dict).")
        .def("__eq__", [](const TransferFunction& a, const TransferFunction& b) { return to_json(a) == to_json(b); })
        .def("__repr__", [](const TransferFunction& tf) {
            return "<vistf.TransferFunction " + std::to_string(tf.intensity_bins) + (tf.is_2d() ? "x" + std::to_string(tf.gradient_bins) : std::string()) + " bins>";
        });
}

}  // namespace vistf::python
