// vistf.render and vistf.render_views: `vistf render`'s one view and `vistf auto-tf --render`'s
// pair of pictures, as numpy images; vistf.write_png writes one.
#include <filesystem>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "compute/autotf/auto_tf.hpp"
#include "engine/render/gpu_renderer.hpp"
#include "engine/render/image_io.hpp"
#include "engine/render/view_frame.hpp"
#include "engine/tf/presets.hpp"
#include "ui/python/src/arrays.hpp"
#include "ui/python/src/bindings.hpp"
#include "ui/python/src/method_args.hpp"
#include "ui/python/src/options.hpp"
#include "ui/python/src/python_progress.hpp"
#include "ui/python/src/session.hpp"

namespace py = pybind11;

namespace vistf::python {

namespace {

const char* const kRenderDoc = R"(render(volume, tf, *, view=None, azimuth=30, elevation=20, distance=0, fov=30, ortho=False,
       size=(512, 512), step=0.5, shading=True, background=(0, 0, 0, 1), exposure="auto",
       seed=1, jitter=True, skipping=True, up=None, flip=(), tf_units="auto") -> numpy array

One view by GPU ray casting, as ``vistf render`` writes it, returned as a (height, width, 4)
uint8 RGBA array (the top row first). ``volume`` is a vistf.Volume or a path; ``tf`` is a TransferFunction, a TF file's path or a
preset name (ct-bone, mr-brain, ...; fitted by ``tf_units``: auto, hu or range); a TF file
that is not there raises OSError (vistf.InputError), a bad keyword ValueError naming it.

  view          "+x" "-x" "+y" "-y" "+z" "-z": the camera on that side; None: the orbit camera
  azimuth       degrees about +z (0 = on +x); elevation: degrees above the xy plane
  distance      eye distance in bounding-sphere radii (0: just fits); fov: degrees; ortho
  size          (width, height) in pixels
  step          sample distance in voxels; shading: Blinn-Phong from the gradient
  background    RGB or RGBA in [0, 1]
  exposure      "auto" (the foreground metered to a mean luma of 115/255) or a gain in (0, 64]
  seed, jitter  the jittered ray starts; skipping: empty-space skipping (same image)
  up, flip      how the grid faces the viewer (vistf render --up, --flip)
)";

const char* const kRenderViewsDoc = R"(render_views(volume, tf, *, size=(512, 512), tile=256, step=0.5, shading=True, exposure="auto",
             up=None, flip=(), tf_units="auto") -> dict

What ``vistf auto-tf --render OUT.png`` writes: {"view": the default view at ``size``,
"sheet": the six axis views at ``tile`` pixels each, 3 columns, labelled, "exposure_gain": the
gain both were shown with}. ``tf`` is taken as render's: a TransferFunction, a TF file's path
or a preset name fitted by ``tf_units`` (auto, hu or range).)";

std::array<float, 4> background_argument(const std::vector<double>& rgba) {
    if (rgba.size() != 3 && rgba.size() != 4) throw py::value_error("background must be (r, g, b) or (r, g, b, a) in [0, 1]");
    std::array<float, 4> out{0, 0, 0, 1};
    for (std::size_t k = 0; k < rgba.size(); ++k) {
        if (!(rgba[k] >= 0 && rgba[k] <= 1)) throw py::value_error("background values must be in [0, 1]");
        out[k] = static_cast<float>(rgba[k]);
    }
    return out;
}

RenderSettings settings_from(const py::object& size_arg, double step, bool shading, const py::object& exposure) {
    RenderSettings s;
    const auto size = int_pair_argument(size_arg, "size", "(width, height)");
    for (const auto v : size)
        if (v < 1 || v > 16384) throw InvalidParameter("size", v, "1..16384 pixels a side");  // before the cast
    s.width = static_cast<std::uint32_t>(size[0]);
    s.height = static_cast<std::uint32_t>(size[1]);
    s.step = step;
    s.shading = shading;
    s.exposure = auto_or_number(exposure, "exposure", 0, 1e-6, 64);
    validate(s);
    return s;
}

}  // namespace

void bind_render(py::module_& m) {
    m.def("render",
          [](const py::object& volume_arg, const py::object& tf_arg, const std::optional<std::string>& view, double azimuth, double elevation,
             double distance, double fov, bool ortho, const py::object& size, double step, bool shading, const std::vector<double>& background,
             const py::object& exposure, std::uint32_t seed, bool jitter, bool skipping, const std::optional<std::string>& up,
             const std::vector<std::string>& flip, const std::string& tf_units) {
              const std::shared_ptr<Volume> volume = volume_argument(volume_arg, "volume");
              RenderSettings s = settings_from(size, step, shading, exposure);
              s.background = background_argument(background);
              s.seed = seed;
              s.jitter = jitter;
              s.skipping = skipping;
              CameraSpec cam = camera_argument(view, azimuth, elevation, up, flip, *volume);  // the other methods' camera
              cam.distance = distance;
              cam.fov_deg = fov;
              cam.orthographic = ortho;
              validate(cam);
              // After the keywords' checks, so that a bad one is not preceded by the fit's warnings.
              const TransferFunction tf = tf_argument(tf_arg, *volume, tf_units, "tf");  // as the CLI takes --tf: a file's gradient in mm
              const RgbaImage image = run_released(py::none(), [&](const Progress&) {
                  const VolumeRenderData vol = prepare_volume(*volume, tf.gradient_max);
                  return render_view(context(), vol, tf, s, cam);
              });
              return image_array(image);
          },
          py::arg("volume"), py::arg("tf"), py::kw_only(), py::arg("view") = py::none(), py::arg("azimuth") = CameraSpec{}.azimuth_deg,
          py::arg("elevation") = CameraSpec{}.elevation_deg, py::arg("distance") = 0.0, py::arg("fov") = CameraSpec{}.fov_deg, py::arg("ortho") = false,
          py::arg("size") = py::make_tuple(512, 512), py::arg("step") = RenderSettings{}.step, py::arg("shading") = true,
          py::arg("background") = std::vector<double>{0, 0, 0, 1}, py::arg("exposure") = "auto", py::arg("seed") = RenderSettings{}.seed,
          py::arg("jitter") = true, py::arg("skipping") = true, py::arg("up") = py::none(), py::arg("flip") = std::vector<std::string>{},
          py::arg("tf_units") = "auto", kRenderDoc);

    m.def("render_views",
          [](const py::object& volume_arg, const py::object& tf_arg, const py::object& size, std::uint32_t tile, double step, bool shading,
             const py::object& exposure, const std::optional<std::string>& up, const std::vector<std::string>& flip, const std::string& tf_units) {
              const std::shared_ptr<Volume> volume = volume_argument(volume_arg, "volume");
              const RenderSettings s = settings_from(size, step, shading, exposure);
              if (tile < 16 || tile > 4096) throw InvalidParameter("tile", tile, "16..4096 pixels");
              const ViewFrame frame = view_frame_argument(*volume, up, flip);
              const TransferFunction tf = tf_argument(tf_arg, *volume, tf_units, "tf");  // as the CLI takes --tf: a file's gradient in mm
              const TfRenderings r = run_released(py::none(), [&](const Progress&) {
                  const VolumeRenderData vol = prepare_volume(*volume);
                  const DeviceVolume device_volume(context(), vol);
                  return render_default_and_axis_views(device_volume, tf, s, tile, frame);
              });
              py::dict out;
              out["view"] = image_array(r.view);
              out["sheet"] = image_array(r.sheet);
              out["exposure_gain"] = r.exposure_gain;
              return out;
          },
          py::arg("volume"), py::arg("tf"), py::kw_only(), py::arg("size") = py::make_tuple(512, 512), py::arg("tile") = 256,
          py::arg("step") = RenderSettings{}.step, py::arg("shading") = true, py::arg("exposure") = "auto", py::arg("up") = py::none(),
          py::arg("flip") = std::vector<std::string>{}, py::arg("tf_units") = "auto", kRenderViewsDoc);

    m.def("write_png",
          [](const std::filesystem::path& path, const py::array& image) {
              const RgbaImage rgba = image_from_array(image, "image");
              write_png(path, rgba);
          },
          py::arg("path"), py::arg("image"), "Writes a (height, width, 4) uint8 RGBA array as PNG, atomically.");
}

}  // namespace vistf::python
