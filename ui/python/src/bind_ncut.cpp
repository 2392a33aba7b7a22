// vistf.ncut: `vistf ncut`'s normalized cut of a 2-D map (compute/ncut), with the CLI's option
// names; the result writes what the CLI writes (LABELS.png, LABELS.csv, the overlay).
#include <filesystem>
#include <map>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "compute/ncut/ncut.hpp"
#include "compute/ncut/ncut_images.hpp"
#include "compute/ncut/ncut_inputs.hpp"
#include "engine/render/image_io.hpp"
#include "engine/util/errors.hpp"
#include "ui/python/src/bindings.hpp"
#include "ui/python/src/method_args.hpp"
#include "ui/python/src/python_progress.hpp"

namespace py = pybind11;

namespace vistf::python {

namespace {

const char* const kNcutDoc = R"(ncut(map, k=10, *, radius=1, sigma_i=None, sigma_x=None, method="multiclass",
     eigen_method="auto", tolerance=1e-3, restarts=None, refine=True, mask=None, seed=0,
     progress=None) -> NcutResult

Normalized-cut segmentation (Shi & Malik) of a 2-D map, as ``vistf ncut``. ``map`` is a
(height, width) numeric array or a map file's path (16-bit grey PNG, float CSV, 2-D .npy);
NaN pixels are left out. The keywords are the CLI's options, with its defaults:

  k             number of segments, 1..100000
  radius        pixels at distance <= radius are joined, (0, 20] (1: 4-neighbours)
  sigma_i       value scale of the affinity; None: 0.1 x the value range
  sigma_x       distance scale in pixels; None: radius
  method        "multiclass" (Yu-Shi discretisation) or "recursive" (2-way cuts)
  eigen_method  "auto", "shift-invert", "lanczos" or "dense"
  tolerance     eigenvector residual |Mv - lambda v|, [1e-12, 0.1]
  restarts      seeded starts of the multiclass discretisation, 1..1000; None: automatic
  refine        the greedy refinement of the labels on the graph (False: --no-refine)
  mask          a map of the same size (array or path); pixels <= 0 there are left out
  seed          seed of the random choices
  progress      None or callable(stage, fraction)

The GIL is released while it runs; Ctrl-C cancels it between stages (KeyboardInterrupt).
Parameters out of range raise ValueError naming the keyword; unreadable files OSError.)";

struct NcutOutput {
    io::Map2D map;
    NcutResult result;
};

double in_range(const char* keyword, double v, double lo, double hi, const char* range) {
    if (!(v >= lo && v <= hi)) throw InvalidParameter(keyword, v, range);
    return v;
}

NcutParams params_from(int k, double radius, std::optional<double> sigma_i, std::optional<double> sigma_x, const std::string& method,
                       const std::string& eigen_method, double tolerance, std::optional<int> restarts, bool refine, std::int64_t seed) {
    NcutParams p;
    if (k < 1 || k > 100000) throw InvalidParameter("k", k, "1..100000");
    p.k = k;
    p.radius = in_range("radius", radius, 1e-6, 20, "[1e-6, 20] pixels");
    if (sigma_i) p.sigma_i = in_range("sigma_i", *sigma_i, 1e-12, 1e12, "[1e-12, 1e12] or None");
    if (sigma_x) p.sigma_x = in_range("sigma_x", *sigma_x, 1e-12, 1e12, "[1e-12, 1e12] pixels or None");
    if (seed < 0 || seed > 0xffffffffll) throw InvalidParameter("seed", seed, "0..4294967295");
    p.seed = static_cast<std::uint32_t>(seed);
    p.method = parse_ncut_method(method);
    p.eigen_method = parse_eigen_method(eigen_method);
    p.tolerance = in_range("tolerance", tolerance, 1e-12, 0.1, "[1e-12, 0.1]");
    if (restarts) {
        if (*restarts < 1 || *restarts > 1000) throw InvalidParameter("restarts", *restarts, "1..1000 or None");
        p.restarts = *restarts;
    }
    p.refine = refine;
    return p;
}

}  // namespace

void bind_ncut(py::module_& m) {
    py::class_<NcutOutput, std::shared_ptr<NcutOutput>>(m, "NcutResult", "What ncut found: the labels per pixel, the segments, the eigen-solver's figures.")
        .def_property_readonly("labels", [](const NcutOutput& o) { return label_array(o.map.width, o.map.height, o.result.labels); },
                               "(height, width) int32: 0..k-1 per pixel, -1 where left out (as LABELS.csv).")
        .def_property_readonly("image", [](const NcutOutput& o) { return rgba8_array(o.map.width, o.map.height, ncut_label_rgba(o.map.width, o.map.height, o.result.labels)); },
                               "LABELS.png as (height, width, 4) uint8: segments in colour, boundaries dark, left-out pixels black.")
        .def_property_readonly("overlay", [](const NcutOutput& o) { return rgba8_array(o.map.width, o.map.height, ncut_overlay_rgba(o.map, o.result.labels)); },
                               "The CLI's --overlay picture: the map in grey with the segments' boundaries in red.")
        .def_property_readonly("map", [](const NcutOutput& o) { return map_array(o.map); }, "The input map, (height, width) float32.")
        .def_property_readonly("segment_sizes", [](const NcutOutput& o) { return o.result.segment_sizes; })
        .def_property_readonly("ncut_value", [](const NcutOutput& o) { return o.result.ncut_value; })
        .def_property_readonly("eigenvalues", [](const NcutOutput& o) { return o.result.eigenvalues; })
        .def_property_readonly("eigen_iterations", [](const NcutOutput& o) { return o.result.eigen_iterations; })
        .def_property_readonly("eigen_method", [](const NcutOutput& o) { return std::string(eigen_method_name(o.result.eigen_method)); },
                               "The eigensolver chosen (of the last split for method=\"recursive\").")
        .def_property_readonly("eigen_matvecs", [](const NcutOutput& o) { return o.result.eigen_matvecs; })
        .def_property_readonly("eigen_residual", [](const NcutOutput& o) { return o.result.eigen_residual; })
        .def_property_readonly("eigen_note", [](const NcutOutput& o) { return o.result.eigen_note; })
        .def_property_readonly("filter_degree", [](const NcutOutput& o) { return o.result.filter_degree; })
        .def_property_readonly("predicted_factor_nonzeros", [](const NcutOutput& o) { return o.result.predicted_factor_nonzeros; })
        .def_property_readonly("separated_parts", [](const NcutOutput& o) { return o.result.separated_parts; })
        .def_property_readonly("detached_pixels", [](const NcutOutput& o) { return o.result.detached_pixels; })
        .def_property_readonly("edges", [](const NcutOutput& o) { return o.result.edges; })
        .def_property_readonly("graph_bytes", [](const NcutOutput& o) { return o.result.graph_bytes; })
        .def_property_readonly("peak_memory_bytes", [](const NcutOutput& o) { return o.result.peak_memory_bytes; })
        .def_property_readonly("restarts", [](const NcutOutput& o) { return o.result.restarts; })
        .def_property_readonly("ncut_before_refine", [](const NcutOutput& o) { return o.result.ncut_before_refine; })
        .def_property_readonly("refine_moves", [](const NcutOutput& o) { return o.result.refine_moves; })
        .def_property_readonly("refine_group_moves", [](const NcutOutput& o) { return o.result.refine_group_moves; })
        .def_property_readonly("refine_passes", [](const NcutOutput& o) { return o.result.refine_passes; })
        .def_property_readonly("invalid_pixels", [](const NcutOutput& o) { return o.result.invalid_pixels; })
        .def_property_readonly("sigma_i", [](const NcutOutput& o) { return o.result.sigma_i; }, "As used.")
        .def_property_readonly("sigma_x", [](const NcutOutput& o) { return o.result.sigma_x; }, "As used.")
        .def_property_readonly("timings", [](const NcutOutput& o) {
            const auto& t = o.result.timings_s;
            return std::map<std::string, double>{{"affinity", t.affinity}, {"eigen", t.eigen}, {"discretize", t.discretize}, {"refine", t.refine}, {"total", t.total}};
        }, "Seconds per stage, as the CLI report's timings_s.")
        .def("save",
             [](const NcutOutput& o, const std::filesystem::path& path, const std::optional<std::filesystem::path>& overlay) {
                 const auto w = static_cast<std::uint32_t>(o.map.width), h = static_cast<std::uint32_t>(o.map.height);
                 const auto csv = ncut_labels_csv(path);
                 write_png(path, w, h, ncut_label_rgba(o.map.width, o.map.height, o.result.labels));
                 io::write_label_csv(csv, o.map.width, o.map.height, o.result.labels);
                 std::vector<std::string> written{path.string(), csv.string()};
                 if (overlay) {
                     write_png(*overlay, w, h, ncut_overlay_rgba(o.map, o.result.labels));
                     written.push_back(overlay->string());
                 }
                 return written;
             },
             py::arg("path"), py::kw_only(), py::arg("overlay") = py::none(),
             "Writes what ``vistf ncut -o PATH [--overlay OVERLAY]`` writes: PATH (the label picture), the labels as CSV beside it "
             "(PATH with .csv) and the overlay; returns the paths written.");

    m.def("ncut",
          [](const py::object& map_arg, int k, double radius, std::optional<double> sigma_i, std::optional<double> sigma_x, const std::string& method,
             const std::string& eigen_method, double tolerance, std::optional<int> restarts, bool refine, const py::object& mask_arg, std::int64_t seed,
             py::object progress) {
              const NcutParams params = params_from(k, radius, sigma_i, sigma_x, method, eigen_method, tolerance, restarts, refine, seed);
              auto out = std::make_shared<NcutOutput>();
              out->map = map_argument(map_arg, "map");
              const std::optional<io::Map2D> mask = mask_arg.is_none() ? std::nullopt : std::optional<io::Map2D>(map_argument(mask_arg, "mask"));
              const NcutInput in = ncut_input(out->map, mask ? &*mask : nullptr, is_path(mask_arg) ? path_string(mask_arg) : "");
              out->result = run_released(progress, [&](const Progress& p) { return normalized_cut(in, params, p); });
              return out;
          },
          py::arg("map"), py::arg("k") = NcutParams{}.k, py::kw_only(), py::arg("radius") = NcutParams{}.radius, py::arg("sigma_i") = py::none(),
          py::arg("sigma_x") = py::none(), py::arg("method") = "multiclass", py::arg("eigen_method") = "auto", py::arg("tolerance") = NcutParams{}.tolerance,
          py::arg("restarts") = py::none(), py::arg("refine") = NcutParams{}.refine, py::arg("mask") = py::none(), py::arg("seed") = NcutParams{}.seed,
          py::arg("progress") = py::none(), kNcutDoc);
}

}  // namespace vistf::python
