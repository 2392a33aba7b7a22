// vistf.rules.apply: `vistf rules apply`'s rule-enhanced TF on a volume (compute/rules:
// apply_rules), with the CLI's option names; the result saves TARGET.nii.gz as the CLI writes it.
#include <algorithm>
#include <filesystem>
#include <map>
#include <stdexcept>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "compute/rules/rule_outputs.hpp"
#include "compute/rules/rule_render.hpp"
#include "compute/rules/rule_template.hpp"
#include "compute/rules/rule_tf.hpp"
#include "engine/io/nifti_writer.hpp"
#include "engine/render/image_io.hpp"
#include "engine/render/pictures_beside.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/sibling_path.hpp"
#include "ui/python/src/arrays.hpp"
#include "ui/python/src/bindings.hpp"
#include "ui/python/src/method_args.hpp"
#include "ui/python/src/python_progress.hpp"
#include "ui/python/src/rule_labels.hpp"
#include "ui/python/src/session.hpp"

namespace py = pybind11;

namespace vistf::python {

namespace {

const char* const kApplyDoc = R"(apply(volume, rules, *, labels=None, slices=None, axis="z", target_label=None,
      refine="template", max_sel2d=30, k=1.0, context=0.25, tf=None, tf_units="auto",
      render=False, size=(512, 512), view=None, azimuth=30, elevation=20, up=None, flip=(),
      progress=None) -> RulesApplyResult

``vistf rules apply``: counts per voxel the rules of a template it satisfies (n_fs), refines
them into one connected target (Algorithm 2) and, with render=True, renders the default and
the enhanced opacity o_e = o_d (1 + k log(n_fs + 1)) (eq. 5.3). ``volume``: a vistf.Volume or
a path; ``rules``: a RuleTemplate or RULES.json's path. The keywords are the CLI's options:

  labels          as rules.learn's, optional here: with a label volume the result has dice,
                  precision and recall, and the interval baseline's
  slices          the labelled slices (as rules.learn's)
  axis            "x", "y" or "z": their normal
  target_label    target = voxels equal to it (None: every non-zero voxel)
  refine          "template" (the refinement learned with the template), "thesis" or
                  "learned" (learned again on labels)
  max_sel2d       cap of the 2-D components kept per slice, 1..1000
  k               enhancement strength, [0, 100]
  context         opacity factor outside the target in the enhanced rendering, [0, 1]
  tf              o_d: a TransferFunction, TF file or preset; None: 0.25 x int x gmag
  tf_units        how a preset is fitted: "auto", "hu" or "range"
  render          also render the default and enhanced views (result.images)
  size            (width, height), 16..8192 pixels a side
  view            "+x" "-x" "+y" "-y" "+z" "-z": the camera on that side; None: orbit
  azimuth         degrees about +z (0 = on +x), [-360, 360]
  elevation       degrees above the xy plane, [-90, 90]
  up              the grid axis that points up (+x ... -z); None: the file's orientation
  flip            grid axes to mirror ("x", "y", "z")
  progress        None or callable(stage, fraction)

The result's ``images`` are 'refinement' (the refinement steps on one slice) and, with
render=True, 'default', 'enhanced' and 'sheet'; ``save(PATH, render=R.png)`` writes what
``-o PATH --render R.png`` writes. ``rules`` may be rules.learn's ``result.template``.
What the CLI warns about (a template that fits the volume poorly) is issued as UserWarning.)";

struct ApplyOutput {
    std::shared_ptr<Volume> volume;
    ApplyResult result;
    std::shared_ptr<Volume> target;
    std::optional<RuleLabels> labels;
    std::vector<std::pair<std::string, RgbaImage>> pictures;  ///< apply_pictures, made with the result
    std::optional<EnhancedRenders> renders;  ///< with render=True
};

py::array counts_array(const std::vector<std::uint8_t>& counts, const std::array<std::size_t, 3>& dims) {
    if (counts.size() != dims[0] * dims[1] * dims[2])
        throw std::logic_error("internal error: " + std::to_string(counts.size()) + " counts for a grid of " + std::to_string(dims[0] * dims[1] * dims[2]) + " voxels");
    py::array_t<std::uint8_t> a({static_cast<py::ssize_t>(dims[2]), static_cast<py::ssize_t>(dims[1]), static_cast<py::ssize_t>(dims[0])});
    std::copy(counts.begin(), counts.end(), a.mutable_data());
    return a;
}

py::object agreement_dict(const std::optional<Agreement>& a) {
    if (!a) return py::none();
    py::dict d;
    d["dice"] = a->dice;
    d["precision"] = a->precision;
    d["recall"] = a->recall;
    d["predicted_voxels"] = a->predicted;
    d["truth_voxels"] = a->truth;
    return d;
}

py::object template_fit_dict(const std::optional<TemplateFit>& fit) {
    if (!fit) return py::none();
    py::dict js;
    for (const auto& a : fit->attributes) js[attribute_name(a.attribute)] = a.js_divergence;
    py::dict d;
    d["js_divergence"] = js;
    d["target_share"] = fit->target_share;
    d["training_target_share"] = fit->training_target_share;
    d["poor"] = fit->poor;
    return d;
}

}  // namespace

void bind_rules_apply(py::module_& rules) {
    py::class_<ApplyOutput, std::shared_ptr<ApplyOutput>>(rules, "RulesApplyResult", "What rules.apply found: n_fs, the refined target, the scores.")
        .def_property_readonly("target", [](const ApplyOutput& o) { return o.target; },
                               "The refined target as a vistf.Volume (uint8: n_fs inside it, 0 elsewhere), placed as the input.")
        .def("save",
             [](const ApplyOutput& o, const std::filesystem::path& path, bool pictures, const std::optional<std::filesystem::path>& render) {
                 if (render && !o.renders) throw py::value_error("render= needs the renderings: call rules.apply(..., render=True)");
                 io::write_nifti(path, *o.target);
                 std::vector<std::string> written{path.string()};
                 if (pictures)
                     for (const auto& p : write_pictures_beside(path, o.pictures)) written.push_back(p);
                 if (render) {
                     write_png(*render, o.renders->sheet);
                     written.push_back(render->string());
                 }
                 return written;
             },
             py::arg("path"), py::kw_only(), py::arg("pictures") = true, py::arg("render") = py::none(),
             "Writes what ``vistf rules apply -o PATH [--render R.png]`` writes: the target (NIfTI, .nii or .nii.gz), with pictures "
             "PATH_refinement.png, and with render=R.png the default and enhanced renderings side by side; returns the paths written.")
        .def_property_readonly("counts", [](const ApplyOutput& o) { return counts_array(o.result.counts, o.volume->dims); }, "n_fs per voxel before refinement, (z, y, x) uint8.")
        .def_property_readonly("thresholded", [](const ApplyOutput& o) { return counts_array(o.result.refinement.thresholded, o.volume->dims); })
        .def_property_readonly("selected2d", [](const ApplyOutput& o) { return counts_array(o.result.refinement.selected2d, o.volume->dims); })
        .def_property_readonly("refine", [](const ApplyOutput& o) { return std::string(refine_mode_name(o.result.refine_mode)); }, "The refinement that ran.")
        .def_property_readonly("threshold", [](const ApplyOutput& o) { return o.result.refinement.threshold; })
        .def_property_readonly("sel2d", [](const ApplyOutput& o) { return o.result.refinement.sel2d; })
        .def_property_readonly("sel2d_trace", [](const ApplyOutput& o) { return o.result.refinement.sel2d_trace; })
        .def_property_readonly("target_voxels", [](const ApplyOutput& o) {
            const auto& r = o.result.refinement.refined;
            return static_cast<std::size_t>(std::count_if(r.begin(), r.end(), [](std::uint8_t c) { return c > 0; }));
        })
        .def_property_readonly("nonbackground_voxels", [](const ApplyOutput& o) { return o.result.background.foreground_voxels; })
        .def_property_readonly("template_fit", [](const ApplyOutput& o) { return template_fit_dict(o.result.fit); },
                               "How far the volume's attributes are from the learning volume's: js_divergence per attribute, target_share, "
                               "training_target_share, poor; None for a template without a training profile.")
        .def_property_readonly("labelled_dice", [](const ApplyOutput& o) { return o.labels ? py::cast(o.result.refinement.labelled_dice) : py::none(); })
        .def_property_readonly("agreement", [](const ApplyOutput& o) { return agreement_dict(o.result.agreement); },
                               "With a label volume: dice, precision, recall, predicted_voxels, truth_voxels over all slices; else None.")
        .def_property_readonly("baseline", [](const ApplyOutput& o) -> py::object {
            if (!o.result.baseline) return py::none();
            py::dict d;
            d["interval"] = std::array<double, 2>{o.result.baseline->lo, o.result.baseline->hi};
            d["labelled_dice"] = o.result.baseline->labelled_dice;
            if (o.result.baseline_agreement) d.attr("update")(agreement_dict(o.result.baseline_agreement));
            return d;
        }, "With labels: the interval baseline (interval, labelled_dice, and with a label volume its agreement); else None.")
        .def_property_readonly("warnings", [](const ApplyOutput& o) { return o.result.warnings; })
        .def_property_readonly("images", [](const ApplyOutput& o) {
            py::dict d;
            for (const auto& [suffix, image] : o.pictures) d[py::str(picture_name(suffix))] = image_array(image);
            if (o.renders) {
                d["default"] = image_array(o.renders->plain);
                d["enhanced"] = image_array(o.renders->enhanced);
                d["sheet"] = image_array(o.renders->sheet);
            }
            return d;
        }, "'refinement' (the refinement steps on one slice, as save() writes it) and, with render=True, 'default', 'enhanced' and "
           "'sheet' (both side by side, as --render writes it); (height, width, 4) uint8.")
        .def_property_readonly("timings", [](const ApplyOutput& o) {
            const auto& t = o.result.timings_s;
            return std::map<std::string, double>{{"attributes", t.attributes}, {"evaluation", t.evaluation}, {"refinement", t.refinement},
                                                 {"baseline", t.baseline}, {"total", t.total}};
        });

    rules.def("apply",
              [](const py::object& volume_arg, const py::object& rules_arg, const py::object& labels_arg, const py::object& slices, const std::string& axis,
                 std::optional<double> target_label, const std::string& refine, int max_sel2d, double k, double context_factor, const py::object& tf_arg,
                 const std::string& tf_units, bool render, const py::object& size, const std::optional<std::string>& view, double azimuth,
                 double elevation, const std::optional<std::string>& up, const std::vector<std::string>& flip, py::object progress) {
                  RuleApplyParams p;
                  p.refine.mode = parse_refine_mode(refine);
                  p.refine.max_sel2d = max_sel2d;
                  validate(p, !labels_arg.is_none());
                  const Enhancement enhancement{k, context_factor};
                  validate(enhancement);
                  const auto wh = size_argument(size);
                  const std::shared_ptr<RuleTemplate> tm = py::isinstance<RuleTemplate>(rules_arg) ? rules_arg.cast<std::shared_ptr<RuleTemplate>>()
                                                           : is_path(rules_arg) ? std::make_shared<RuleTemplate>(load_rule_template(path_string(rules_arg)))
                                                                                : throw py::value_error("rules must be a RuleTemplate or RULES.json's path");
                  auto o = std::make_shared<ApplyOutput>();
                  o->volume = volume_argument(volume_arg, "volume");
                  const Volume& volume = *o->volume;
                  const CameraSpec camera = camera_argument(view, azimuth, elevation, up, flip, volume);
                  const TransferFunction tf = tf_arg.is_none() ? intensity_gradient_tf() : tf_argument(tf_arg, volume, tf_units, "tf");
                  o->labels = rule_labels(labels_arg, slices, axis, target_label, volume);
                  const auto& labels = o->labels;
                  run_released(progress, [&](const Progress& pr) {
                      o->result = apply_rules(context(), volume, *tm, labels ? &labels->slices : nullptr, labels && labels->truth ? &*labels->truth : nullptr, p, pr);
                      o->pictures = apply_pictures(volume, o->result, labels ? &labels->slices : nullptr, *tm);
                      return 0;
                  });
                  warn_all(o->result.warnings);
                  o->target = std::make_shared<Volume>(target_volume(volume, o->result));
                  if (render) {
                      RenderSettings s;
                      s.width = wh[0];
                      s.height = wh[1];
                      o->renders = run_released(py::none(), [&](const Progress&) {
                          return render_enhanced(context(), volume, tf, o->result.refinement.refined, enhancement, s, camera);
                      });
                  }
                  return o;
              },
              py::arg("volume"), py::arg("rules"), py::kw_only(), py::arg("labels") = py::none(), py::arg("slices") = py::none(), py::arg("axis") = "z",
              py::arg("target_label") = py::none(), py::arg("refine") = "template", py::arg("max_sel2d") = RefineParams{}.max_sel2d, py::arg("k") = Enhancement{}.k,
              py::arg("context") = Enhancement{}.context, py::arg("tf") = py::none(), py::arg("tf_units") = "auto", py::arg("render") = false,
              py::arg("size") = py::make_tuple(512, 512), py::arg("view") = py::none(), py::arg("azimuth") = CameraSpec{}.azimuth_deg,
              py::arg("elevation") = CameraSpec{}.elevation_deg, py::arg("up") = py::none(), py::arg("flip") = std::vector<std::string>{},
              py::arg("progress") = py::none(), kApplyDoc);
}

}  // namespace vistf::python
