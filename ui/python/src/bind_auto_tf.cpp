// vistf.auto_tf: `vistf auto-tf`'s pipeline (run_auto_tf), with the CLI's option names.
#include <filesystem>
#include <map>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "compute/autotf/auto_tf.hpp"
#include "compute/autotf/diagnostics.hpp"
#include "engine/render/image_io.hpp"
#include "engine/render/pictures_beside.hpp"
#include "engine/util/sibling_path.hpp"
#include "ui/python/src/arrays.hpp"
#include "ui/python/src/bindings.hpp"
#include "ui/python/src/method_args.hpp"
#include "ui/python/src/options.hpp"
#include "ui/python/src/python_progress.hpp"
#include "ui/python/src/session.hpp"

namespace py = pybind11;

namespace vistf::python {

namespace {

const char* const kAutoTfDoc = R"(auto_tf(volume, *, target="int", threshold=1e-5, prior_int=None, prior_sigma=20,
        views="all6", rays=None, iterations=10, tolerance=0, newton_step=0.05,
        step_rule="limit", opacity_scale="auto", segments=10, progress=None) -> AutoTfResult

The visibility-driven 2-D TF of ``vistf auto-tf`` (256 intensity x 16 gradient-magnitude
bins): opacities by Newton's method on the Jensen-Shannon divergence between the visibility
seen from ``views`` viewpoints and a target, colours by normalized cut of the 256 x 256 log IGM
histogram in CIELAB. ``volume``: a vistf.Volume or a path. The keywords are the CLI's
options, with its defaults:

  target         int, gmag, occ-int, occ-gmag; or the baselines prop-int, prop-gmag
  threshold      bins with occurrence < threshold x voxels get zero target
  prior_int      prior-knowledge intensity 0..255 (a Gaussian weight on the target), or None
  prior_sigma    its width in intensity bins
  views          "all6" (or 6): the axis views; another N spreads N viewpoints on a sphere
  rays           rays per view side; None: the volume's largest dimension, at most 256
  iterations     Newton iterations
  tolerance      stop earlier when D_JS changes by less (0: run them all)
  newton_step    Newton's step s
  step_rule      "limit" (each opacity moves by at most s) or "scale" (the thesis's eq. 3.13)
  opacity_scale  "auto" (as opaque as D_JS allows) or a fixed optical-depth factor in [1, 64]
  segments       colour segments
  progress       None or callable(stage, fraction)

The GIL is released while it runs; Ctrl-C cancels it between steps (KeyboardInterrupt).
Parameters out of range raise ValueError naming the keyword.)";

AutoTfParams params_from(const std::string& target, double threshold, std::optional<double> prior_int, double prior_sigma, const py::object& views,
                         std::optional<std::uint32_t> rays, int iterations, double tolerance, double newton_step, const std::string& step_rule,
                         const py::object& opacity_scale, int segments) {
    AutoTfParams p;
    p.target = target;
    p.target_params.threshold = threshold;
    p.target_params.prior_intensity = prior_int;
    p.target_params.prior_sigma = prior_sigma;
    p.visibility.views = views_argument(views);
    if (rays) {
        if (*rays < 16 || *rays > 2048) throw InvalidParameter("rays", *rays, "16..2048 or None");
        p.visibility.image = *rays;
    }
    p.newton.iterations = iterations;
    p.newton.tolerance = tolerance;
    p.newton.step = newton_step;
    p.newton.rule = parse_step_rule(step_rule);
    p.opacity_scale = auto_or_number(opacity_scale, "opacity_scale", kAutoOpacityScale, 1, 64);
    p.color.segments = segments;
    validate(p);
    return p;
}

py::dict diagnostics_of(const AutoTfResult& r) {
    py::dict images;
    for (const auto& [suffix, image] : auto_tf_pictures(r)) images[py::str(picture_name(suffix))] = image_array(image);
    return images;
}

}  // namespace

void bind_auto_tf(py::module_& m) {
    py::class_<AutoTfResult, std::shared_ptr<AutoTfResult>>(m, "AutoTfResult", "What auto_tf found: the TF, D_JS per Newton evaluation, the level, the times.")
        .def_property_readonly("tf", [](const AutoTfResult& r) { return std::make_shared<TransferFunction>(r.tf); })
        .def_property_readonly("js_divergence", &AutoTfResult::js_divergence, "D_JS per Newton evaluation, the initial TF's first (empty for the baselines).")
        .def_property_readonly("js_divergence_shown", &AutoTfResult::js_divergence_shown, "D_JS of the TF returned, after the opacity level (0 for the baselines).")
        .def_property_readonly("opacity_scale", [](const AutoTfResult& r) { return r.level ? r.level->scale : 1.0; }, "The optical-depth factor chosen after Newton.")
        .def_property_readonly("visibility_runs", [](const AutoTfResult& r) { return r.visibility_runs; })
        .def_property_readonly("visibility_replay", [](const AutoTfResult& r) { return r.visibility_replay; })
        .def_property_readonly("timings", [](const AutoTfResult& r) {
            const auto& t = r.timings_s;
            return std::map<std::string, double>{{"histogram", t.histogram}, {"visibility_setup", t.visibility_setup}, {"optimization", t.optimization},
                                                 {"ncut", t.ncut}, {"color", t.color}};
        }, "Seconds per stage, as the CLI's report's stages.")
        .def("diagnostics", &diagnostics_of,
             "The CLI's pictures beside TF.json as (height, width, 4) uint8 arrays: 'histogram', and after Newton 'visibility' and 'convergence'.")
        .def("save",
             [](const AutoTfResult& r, const std::filesystem::path& path) {
                 if (path.extension() != ".json") throw py::value_error("path must end in .json (TF.json), got " + path.string());
                 save_transfer_function(path, r.tf);
                 std::vector<std::string> written{path.string()};
                 for (const auto& p : write_pictures_beside(path, auto_tf_pictures(r))) written.push_back(p);
                 return written;
             },
             py::arg("path"), "Writes what ``vistf auto-tf -o PATH`` writes: the TF and PATH_histogram.png, PATH_visibility.png and PATH_convergence.png "
             "(the last two after Newton); returns the paths written.");

    m.def("auto_tf",
          [](const py::object& volume_arg, const std::string& target, double threshold, std::optional<double> prior_int, double prior_sigma,
             const py::object& views, std::optional<std::uint32_t> rays, int iterations, double tolerance, double newton_step,
             const std::string& step_rule, const py::object& opacity_scale, int segments, py::object progress) {
              const std::shared_ptr<Volume> volume = volume_argument(volume_arg, "volume");
              AutoTfParams params = params_from(target, threshold, prior_int, prior_sigma, views, rays, iterations, tolerance, newton_step, step_rule,
                                                opacity_scale, segments);
              params.source = volume->source;  // the TF names its file, as the CLI's does
              auto result = run_released(progress, [&](const Progress& p) {
                  const VolumeRenderData vol = prepare_volume(*volume);
                  const DeviceVolume device_volume(context(), vol);
                  return std::make_shared<AutoTfResult>(run_auto_tf(device_volume, params, p));
              });
              return result;
          },
          py::arg("volume"), py::kw_only(), py::arg("target") = "int", py::arg("threshold") = TargetParams{}.threshold, py::arg("prior_int") = py::none(),
          py::arg("prior_sigma") = TargetParams{}.prior_sigma, py::arg("views") = "all6", py::arg("rays") = py::none(),
          py::arg("iterations") = NewtonParams{}.iterations, py::arg("tolerance") = NewtonParams{}.tolerance, py::arg("newton_step") = NewtonParams{}.step,
          py::arg("step_rule") = "limit", py::arg("opacity_scale") = "auto", py::arg("segments") = ColorTfParams{}.segments, py::arg("progress") = py::none(),
          kAutoTfDoc);
}

}  // namespace vistf::python
