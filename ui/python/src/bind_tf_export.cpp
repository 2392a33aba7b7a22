// vistf.tf_export, vistf.tf_import and vistf.tf_list: `vistf tf export|import|list`, a vistf TF
// written for 3D Slicer, ParaView/VTK or niivue with what the conversion loses
// (compute/interop: export_tf), and their files read as vistf TFs.
#include <filesystem>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "compute/interop/tf_export.hpp"
#include "engine/render/device_volume.hpp"
#include "engine/render/render_inputs.hpp"
#include "engine/tf/interop/foreign_tf.hpp"
#include "engine/tf/presets.hpp"
#include "engine/util/errors.hpp"
#include "ui/python/src/bindings.hpp"
#include "ui/python/src/method_args.hpp"
#include "ui/python/src/python_progress.hpp"
#include "ui/python/src/session.hpp"

namespace py = pybind11;

namespace vistf::python {

namespace {

const char* const kExportDoc = R"(tf_export(tf, *, to, out=None, volume=None, name=None, tf_units="auto", views=None,
          vtk_size=None, progress=None) -> TfExportResult

``vistf tf export``: writes a TF (a TransferFunction, a TF file, a preset or another tool's
file) for another tool and measures what the conversion loses on the volume the TF is for.

  to        "slicer-vp" (3D Slicer .vp), "slicer-json" (.vp.json), "paraview" (preset .json,
            1-D), "vtk" (the 2-D table as .vti, with OUT_apply.py) or "niivue" (colormap .json,
            with OUT_apply.js)
  out       the file to write (and the script beside it); its name is the preset's name and
            the file the VTK script opens; None: nothing written (result.files holds the texts);
            in a folder that is not there: OSError before any work
  volume    the volume the TF is for (vistf.Volume or path); None: the one its provenance names
  name      the name inside the file (default: out's name)
  tf_units  how a preset TF fits the volume: "auto", "hu" or "range"
  views     viewpoints of the loss's visibility, 1..1000 (None: 6, or an auto-TF's own)
  vtk_size  (width, height) texels of the vtk table, 2..4096 (to="vtk" only; default 256 x 256)
  progress  None or callable(stage, fraction)

The result's ``report`` is the CLI report's loss fields: opacity_l2, js_divergence and
js_to_original per format, keeps_most, target.)";

struct ExportOutput {
    TfExportResult result;
    std::vector<std::string> written;
};

py::dict loss_dict(const TfExportLoss& l) {
    py::dict d;
    d["format"] = name_of(l.format);
    d["opacity_l2"] = l.opacity_l2;
    d["js_divergence"] = l.js_divergence;
    d["js_to_original"] = l.js_to_original;
    return d;
}

}  // namespace

void bind_tf_export(py::module_& m) {
    py::class_<ExportOutput, std::shared_ptr<ExportOutput>>(m, "TfExportResult", "What tf_export wrote and what the conversion loses.")
        .def_property_readonly("format", [](const ExportOutput& o) { return std::string(name_of(o.result.format)); })
        .def_property_readonly("form", [](const ExportOutput& o) { return std::string(form_of(o.result.format)); }, "The form the tool renders.")
        .def_property_readonly("files", [](const ExportOutput& o) {
            py::dict d;
            for (const auto& f : o.result.files) d[py::str(f.suffix)] = f.text;
            return d;
        }, "The texts by suffix: \"\" the file named by out, \"_apply.py\" / \"_apply.js\" the script beside it.")
        .def_property_readonly("written", [](const ExportOutput& o) { return o.written; }, "The paths written (empty without out).")
        .def_property_readonly("loss", [](const ExportOutput& o) { return loss_dict(o.result.loss()); }, "The chosen format's loss.")
        .def_property_readonly("formats", [](const ExportOutput& o) {
            py::list list;
            for (const auto& l : o.result.formats) list.append(loss_dict(l));
            return list;
        }, "Every format's loss.")
        .def_property_readonly("keeps_most", [](const ExportOutput& o) { return std::string(name_of(o.result.keeps_most)); })
        .def_property_readonly("js_divergence_original", [](const ExportOutput& o) { return o.result.js_divergence_original; })
        .def_property_readonly("target", [](const ExportOutput& o) { return o.result.target; }, "What D_JS is measured against, in words.")
        .def_property_readonly("niivue_gradient_exponent", [](const ExportOutput& o) { return o.result.niivue_gradient_exponent; })
        .def_property_readonly("niivue_gradient_max", [](const ExportOutput& o) { return o.result.niivue_gradient_max; })
        .def_property_readonly("exact_functions", [](const ExportOutput& o) { return o.result.exact_functions; })
        .def_property_readonly("occupied_bins", [](const ExportOutput& o) { return o.result.occupied_bins; })
        .def_property_readonly("vtk_gradient_clamped", [](const ExportOutput& o) { return o.result.vtk_gradient_clamped; })
        .def_property_readonly("report", [](const ExportOutput& o) { return json_object(to_json(o.result).dump()); }, "The CLI report's fields of the export (a dict).");

    m.def("tf_export",
          [](const py::object& tf_arg, const std::string& to, const std::optional<std::filesystem::path>& out, const py::object& volume_arg,
             const std::optional<std::string>& name, const std::string& tf_units, std::optional<int> views,
             const py::object& vtk_size_arg, py::object progress) {
              const auto format = parse_tf_export_format(to);
              if (!format) throw py::value_error("to must be one of " + export_format_names() + ", got \"" + to + "\"");
              if (!vtk_size_arg.is_none() && *format != TfExportFormat::vtk) throw py::value_error("vtk_size applies to to=\"vtk\" only");
              std::optional<std::array<std::int64_t, 2>> vtk_size;
              if (!vtk_size_arg.is_none()) vtk_size = int_pair_argument(vtk_size_arg, "vtk_size", "(width, height)");
              if (out) {
                  // Before the work, as the CLI checks -o: a folder that is not there is an
                  // output that cannot be written (OSError), found in a moment, not after the
                  // loss has been measured.
                  std::error_code ec;
                  const std::filesystem::path folder = out->has_parent_path() ? out->parent_path() : std::filesystem::path(".");
                  if (!std::filesystem::is_directory(folder, ec))
                      throw OutputError("cannot write " + out->string() + ": folder " + folder.string() + " does not exist");
              }
              TfExportParams p = out ? export_params_for(*out, *format) : TfExportParams{};
              p.format = *format;
              if (name) p.name = *name;
              if (views) {
                  if (*views < 1 || *views > 1000) throw InvalidParameter("views", *views, "1..1000");
                  p.visibility.views = *views;
                  p.views_given = true;
              }
              if (vtk_size) {
                  for (const auto v : *vtk_size)
                      if (v < 2 || v > 4096) throw InvalidParameter("vtk_size", v, "2..4096 texels a side");
                  p.vtk_width = static_cast<std::uint32_t>((*vtk_size)[0]);
                  p.vtk_height = static_cast<std::uint32_t>((*vtk_size)[1]);
              }
              validate(p);
              // The volume the TF is for: volume=, else the one its provenance names.
              py::object volume_source = volume_arg;
              if (volume_source.is_none()) {
                  std::optional<TfChoice> choice;
                  if (!py::isinstance<TransferFunction>(tf_arg) && is_path(tf_arg)) choice = tf_choice(tf_arg);
                  const TransferFunction* named_by = py::isinstance<TransferFunction>(tf_arg) ? &tf_arg.cast<const TransferFunction&>()
                                                     : choice && choice->file                 ? &*choice->file
                                                                                              : nullptr;
                  volume_source = py::str(provenance_volume(named_by));
              }
              const auto volume = volume_argument(volume_source, "volume");
              const TransferFunction tf = tf_argument(tf_arg, *volume, tf_units, "tf");
              auto o = std::make_shared<ExportOutput>();
              o->result = run_released(progress, [&](const Progress& pr) {
                  const VolumeRenderData vol = prepare_volume(*volume, tf.gradient_max);
                  const DeviceVolume device_volume(context(), vol);
                  return export_tf(device_volume, tf, p, pr);
              });
              if (out) {
                  write_exported_files(o->result, *out);
                  for (const auto& f : o->result.files) o->written.push_back(exported_path(*out, f).string());
              }
              return o;
          },
          py::arg("tf"), py::kw_only(), py::arg("to"), py::arg("out") = py::none(), py::arg("volume") = py::none(), py::arg("name") = py::none(),
          py::arg("tf_units") = "auto", py::arg("views") = py::none(), py::arg("vtk_size") = py::none(), py::arg("progress") = py::none(), kExportDoc);

    m.def("tf_import",
          [](const py::object& file_arg) {
              if (!is_path(file_arg)) throw py::value_error("file must be a path (FILE or FILE:NAME)");
              return std::make_shared<TransferFunction>(import_foreign_tf(path_string(file_arg)));
          },
          py::arg("file"),
          R"(tf_import(file) -> TransferFunction

``vistf tf import``: another tool's TF file as a vistf TF, in the file's own units: a Slicer
.vp or .vp.json, a preset of a presets.xml ("FILE.xml:CT-AAA"), a ParaView preset
("FILE.json[:NAME]") or a niivue colormap. Save it with .save(path) (what -o TF.json writes).
A malformed or foreign file raises OSError (vistf.InputError) naming its line or field.)");

    m.def("tf_list",
          [](const py::object& file_arg) {
              if (!is_path(file_arg)) throw py::value_error("file must be a path");
              py::list list;
              for (const auto& p : foreign_presets(path_string(file_arg))) {
                  py::dict d;
                  d["name"] = p.name;
                  d["usable"] = p.usable;
                  list.append(d);
              }
              return list;
          },
          py::arg("file"),
          "``vistf tf list``: the presets a Slicer presets.xml or a ParaView preset file holds, in file order: name, usable (False: a colour "
          "map without opacity, not a TF).");
}

}  // namespace vistf::python
