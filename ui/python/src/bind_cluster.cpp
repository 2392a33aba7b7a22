// vistf.cluster and vistf.ClusterSession: `vistf cluster`'s two-level clustering
// (compute/cluster: run_clustering), with the CLI's option names; the result saves what the
// CLI writes (SESSION.json with its sidecars and pictures).
#include <cstring>
#include <filesystem>
#include <map>
#include <stdexcept>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "compute/cluster/cluster_outputs.hpp"
#include "compute/cluster/label_agreement.hpp"
#include "compute/cluster/overview.hpp"
#include "compute/cluster/session.hpp"
#include "compute/cluster/two_level.hpp"
#include "engine/render/image_io.hpp"
#include "engine/render/pictures_beside.hpp"
#include "engine/util/sibling_path.hpp"
#include "engine/util/errors.hpp"
#include "ui/python/src/arrays.hpp"
#include "ui/python/src/bindings.hpp"
#include "ui/python/src/cluster_tables.hpp"
#include "ui/python/src/method_args.hpp"
#include "ui/python/src/python_progress.hpp"
#include "ui/python/src/session.hpp"

namespace py = pybind11;

namespace vistf::python {

namespace {

const char* const kClusterDoc = R"(cluster(volume, *, features=None, neighbourhood=5, entropy_bins=32, normalization="zscore",
        background_threshold=None, background_removal=True, som=256, epochs=10, sample=0.01,
        mode="batch", init="pca", clusters=35, second_level="umatrix", refine_centres=200,
        alpha=0.5, beta=0.01, overview_style="visibility", importance="uniform", size_floor=0.002,
        labels=None, overview=False, size=(512, 512), view=None,
        azimuth=30, elevation=20, up=None, flip=(), seed=0, progress=None) -> ClusterResult

The multidimensional TF by two-level clustering of ``vistf cluster`` (Wang, Chapter 4):
background removal, voxel features, a self-organizing map over a sample of the voxels, a
normalized cut of its U-matrix into clusters, each voxel assigned to the nearest cluster
centre. ``volume`` is a vistf.Volume or a volume file's path. The keywords are the CLI's
options, with its defaults:

  features              None (all eight) or a list / comma-separated string of int, gmag,
                        d2, mean, std, entropy, skew, kurt
  neighbourhood         side of the neighbourhood cube, odd 3..15
  entropy_bins          histogram bins for the entropy, 2..64
  normalization         "zscore" or "minmax": feature scaling before the SOM
  background_threshold  voxels below it connected to the border are background; None: Otsu
  background_removal    False: keep every voxel (--no-background-removal)
  som                   map of som x som neurons, 2..1024
  epochs                training epochs, 1..1000
  sample                fraction of the non-background voxels that trains the map, (0, 1]
  mode                  "batch" (Kohonen's batch map) or "online" (the thesis's online SOM)
  init                  "pca" or "random": the initial map
  clusters              clusters cut from the U-matrix, 1..256
  second_level          "umatrix" or "umatrix-hits"
  refine_centres        at most this many Lloyd steps on the centres, 0..10000
  alpha                 overview opacity alpha x N(int x gmag) + beta: alpha in [0, 0.5]
  beta                  ... and beta in [0, 0.1]
  overview_style        "visibility": eq. 4.11's opacities moved by Newton on D_JS until each
                        cluster gets its share of the overview's visibility; "eq411": the
                        thesis's (vistf cluster --overview STYLE)
  importance            each cluster's share: "uniform" over the clusters above size_floor,
                        "size" (by voxels), a JSON file's path, or a list of weights per cluster
  size_floor            clusters under this fraction of the clustered voxels get no share, [0, 1)
  labels                a label volume on the same grid (vistf.Volume or path): purity and
                        adjusted Rand index of the clusters
  overview              render the overview (every cluster in its overview style)
  size                  its (width, height), 16..8192 pixels a side
  view                  "+x" "-x" "+y" "-y" "+z" "-z": the camera on that side; None: orbit
  azimuth               degrees about +z (0 = on +x), [-360, 360]
  elevation             degrees above the xy plane, [-90, 90]
  up                    the grid axis that points up (+x ... -z); None: the file's orientation
  flip                  grid axes to mirror ("x", "y", "z")
  seed                  seed of the sample, the initial map and the cut
  progress              None or callable(stage, fraction)

The GIL is released while it runs; Ctrl-C cancels it between stages (KeyboardInterrupt).
Parameters out of range raise ValueError naming the keyword; unreadable files OSError.
What the CLI would warn about (fewer clusters than asked for) is issued as UserWarning.)";

struct ClusterOutput {
    std::shared_ptr<Volume> volume;
    ClusterParams params;
    ClusterResult result;
    std::shared_ptr<ClusterSession> session;
    std::optional<RgbaImage> overview;
    std::optional<LabelAgreement> agreement;
    std::vector<std::string> warnings;
};

template <class T>
py::array square_array(const std::vector<T>& v, int m) {
    if (m < 0 || v.size() != static_cast<std::size_t>(m) * static_cast<std::size_t>(m))
        throw std::logic_error("internal error: " + std::to_string(v.size()) + " values for a " + std::to_string(m) + " x " + std::to_string(m) + " map");
    py::array_t<T> a({static_cast<py::ssize_t>(m), static_cast<py::ssize_t>(m)});
    std::copy(v.begin(), v.end(), a.mutable_data());
    return a;
}

std::vector<VoxelFeature> features_argument(const py::object& features) {
    if (features.is_none()) return FeatureParams{}.features;
    if (py::isinstance<py::str>(features)) return parse_features(features.cast<std::string>());
    std::string list;
    for (const auto& f : features) list += (list.empty() ? "" : ",") + py::str(f).cast<std::string>();
    return parse_features(list);
}

}  // namespace

void bind_cluster(py::module_& m) {
    py::class_<ClusterOutput, std::shared_ptr<ClusterOutput>>(m, "ClusterResult", "What cluster found: the clusters, the SOM, the session to save.")
        .def_property_readonly("session", [](const ClusterOutput& o) { return o.session; }, "The ClusterSession (what structures() takes).")
        .def_property_readonly("k", [](const ClusterOutput& o) { return o.result.centres.k; }, "Clusters found (at most clusters=).")
        .def_property_readonly("clusters", [](const ClusterOutput& o) { return cluster_table(*o.session); },
                               "Per cluster: id, size, mean_intensity, mean_gradient, weight (the CLI report's clusters).")
        .def_property_readonly("ids", [](const ClusterOutput& o) { return ids_array(o.result.ids, o.volume->dims); },
                               "(z, y, x) uint16: 0 background, else cluster id 1..k.")
        .def_property_readonly("overview_styles", [](const ClusterOutput& o) { return style_table(o.result.overview); }, "Per cluster: rgb, opacity.")
        .def_property_readonly("u_matrix", [](const ClusterOutput& o) { return square_array(o.result.u_matrix, o.params.som.size); }, "(som, som) float32.")
        .def_property_readonly("neuron_cluster", [](const ClusterOutput& o) { return square_array(o.result.neuron_cluster, o.params.som.size); },
                               "(som, som): each neuron's cluster, 0..k-1.")
        .def_property_readonly("hits", [](const ClusterOutput& o) { return square_array(o.result.training.hits, o.params.som.size); },
                               "(som, som): training samples each neuron is the BMU of.")
        .def_property_readonly("samples", [](const ClusterOutput& o) { return o.result.training.samples; })
        .def_property_readonly("quantization_error", [](const ClusterOutput& o) { return o.result.training.quantization_error; })
        .def_property_readonly("topographic_error", [](const ClusterOutput& o) { return o.result.training.topographic_error; })
        .def_property_readonly("quantization_per_epoch", [](const ClusterOutput& o) { return o.result.training.quantization_per_epoch; })
        .def_property_readonly("som_online_on_device", [](const ClusterOutput& o) { return o.result.training.online_on_device; })
        .def_property_readonly("background_rule", [](const ClusterOutput& o) { return o.result.background.rule; }, "\"otsu\", \"given\" or \"none\".")
        .def_property_readonly("background_threshold", [](const ClusterOutput& o) -> std::optional<double> {
            if (o.result.background.rule == "none") return std::nullopt;
            return o.result.background.threshold;
        })
        .def_property_readonly("nonbackground_voxels", [](const ClusterOutput& o) { return o.result.background.foreground_voxels; })
        .def_property_readonly("ncut_value", [](const ClusterOutput& o) { return o.result.ncut.ncut_value; }, "Of the U-matrix's cut.")
        .def_property_readonly("centre_refinement_iterations", [](const ClusterOutput& o) { return o.result.refinement_iterations; })
        .def_property_readonly("purity", [](const ClusterOutput& o) { return o.agreement ? py::cast(o.agreement->purity) : py::none(); }, "With labels=, else None.")
        .def_property_readonly("adjusted_rand", [](const ClusterOutput& o) { return o.agreement ? py::cast(o.agreement->adjusted_rand) : py::none(); })
        .def_property_readonly("scored_voxels", [](const ClusterOutput& o) { return o.agreement ? py::cast(o.agreement->scored_voxels) : py::none(); })
        .def_property_readonly("overview", [](const ClusterOutput& o) { return o.overview ? image_array(*o.overview) : py::object(py::none()); },
                               "With overview=True: the overview rendering, (height, width, 4) uint8; else None.")
        .def_property_readonly("warnings", [](const ClusterOutput& o) { return o.warnings; })
        .def_property_readonly("overview_visibility", [](const ClusterOutput& o) {
            const ClusterVisibilityResult& v = o.result.overview_visibility;
            py::dict d;
            d["style"] = name_of(o.params.overview.style);
            d["visibility_share"] = v.share_after;
            d["opacity"] = v.opacity;
            d["target"] = v.target;
            d["js_divergence_before"] = v.js_before();
            d["js_divergence_after"] = v.js_after();
            d["js_divergence"] = v.js_divergence;
            d["clusters_above_1_percent"] = v.clusters_seen(0.01);
            return d;
        }, "The overview's visibility per cluster (as `vistf cluster --report` gives it): visibility_share and opacity per cluster, "
           "the target shares, D_JS before and after and per Newton evaluation, and how many clusters get at least 1%.")
        .def_property_readonly("timings", [](const ClusterOutput& o) {
            const auto& t = o.result.timings_s;
            return std::map<std::string, double>{{"region_growing", t.region_growing}, {"features", t.features}, {"som", t.som},
                                                 {"ncut", t.ncut}, {"assignment", t.assignment}, {"overview", t.overview}, {"total", t.total}};
        }, "Seconds per stage.")
        .def("pictures",
             [](const ClusterOutput& o, const std::string& session_name) {
                 py::dict d;
                 for (const auto& [suffix, image] : session_pictures(o.result, o.params.som.size, session_name))
                     d[py::str(picture_name(suffix))] = image_array(image);
                 return d;
             },
             py::arg("session_name") = "session.json",
             "The pictures the CLI writes beside SESSION.json, as (height, width, 4) uint8: 'umatrix', 'som', 'legend' (titled with "
             "session_name) and 'som_convergence'.")
        .def("save",
             [](const ClusterOutput& o, const std::filesystem::path& path) {
                 if (path.extension() != ".json") throw py::value_error("path must end in .json (SESSION.json), got " + path.string());
                 save_session(path, *o.session);
                 std::vector<std::string> written{path.string(), session_som_path(path).string(), session_ids_path(path).string()};
                 for (const auto& p : write_pictures_beside(path, session_pictures(o.result, o.params.som.size, path.filename().string()))) written.push_back(p);
                 return written;
             },
             py::arg("path"),
             "Writes what ``vistf cluster -o PATH`` writes: the session (PATH, PATH's .som.bin and .ids.bin) and PATH_umatrix.png, "
             "PATH_som.png, PATH_legend.png, PATH_som_convergence.png; returns the paths written.");

    m.def("cluster",
          [](const py::object& volume_arg, const py::object& features, int neighbourhood, int entropy_bins, const std::string& normalization,
             std::optional<double> background_threshold, bool background_removal, int som, int epochs, double sample, const std::string& mode,
             const std::string& init, int clusters, const std::string& second_level, int refine_centres, double alpha, double beta,
             const std::string& overview_style, const py::object& importance, double size_floor, const py::object& labels_arg, bool overview, const py::object& size, const std::optional<std::string>& view, double azimuth,
             double elevation, const std::optional<std::string>& up, const std::vector<std::string>& flip, std::int64_t seed, py::object progress) {
              ClusterParams p;
              p.features.features = features_argument(features);
              p.features.neighbourhood = neighbourhood;
              p.features.entropy_bins = entropy_bins;
              p.normalization = normalization;
              p.background.threshold = background_threshold;
              p.background.enabled = background_removal;
              p.som.size = som;
              p.som.epochs = epochs;
              p.sample_fraction = sample;
              p.som.mode = parse_som_mode(mode);
              p.som.init = parse_som_init(init);
              p.clusters = clusters;
              p.second_level = parse_second_level(second_level);
              p.centre_refinement = refine_centres;
              p.overview.alpha = alpha;
              p.overview.beta = beta;
              const auto style = parse_overview_style(overview_style);
              if (!style) throw py::value_error("overview_style must be \"visibility\" or \"eq411\", got \"" + overview_style + "\"");
              p.overview.style = *style;
              if (is_path(importance)) {  // uniform, size or a JSON file
                  set_importance(p.overview.balance, path_string(importance));
              } else {
                  p.overview.balance.importance = "weights";
                  try {
                      p.overview.balance.weights = importance.cast<std::vector<double>>();
                  } catch (const py::cast_error&) {
                      throw py::value_error("importance must be \"uniform\", \"size\", a JSON file's path or a list of one weight per cluster, got " +
                                            std::string(py::repr(importance)));
                  }
              }
              p.overview.balance.size_floor = size_floor;
              if (seed < 0 || seed > 0xffffffffll) throw InvalidParameter("seed", seed, "0..4294967295");
              p.seed = static_cast<std::uint32_t>(seed);
              validate(p);
              const auto wh = size_argument(size);

              auto o = std::make_shared<ClusterOutput>();
              o->volume = volume_argument(volume_arg, "volume");
              o->params = p;
              const CameraSpec camera = camera_argument(view, azimuth, elevation, up, flip, *o->volume);
              std::shared_ptr<Volume> labels;
              std::string labels_name;  // in messages: its file, or the keyword for an array
              if (!labels_arg.is_none()) {
                  labels = volume_argument(labels_arg, "labels");
                  labels_name = labels->source.empty() ? std::string("labels") : labels->source;
                  check_label_grid(*o->volume, o->volume->source.empty() ? std::string("the volume") : o->volume->source, *labels, labels_name);
              }
              o->result = run_released(progress, [&](const Progress& pr) { return run_clustering(context(), *o->volume, p, pr); });
              o->warnings = clustering_warnings(o->result, p);
              warn_all(o->warnings);
              o->session = std::make_shared<ClusterSession>(make_session(o->result, p, o->volume->source, o->volume->dims, o->result.overview));
              if (labels) o->agreement = label_agreement(o->result.ids, *labels, labels_name);
              if (overview)
                  o->overview = run_released(py::none(), [&](const Progress&) {
                      return render_label_view(context(), *o->volume, [&](double step) { return cluster_label_hook(o->result.ids, o->result.overview, step); }, wh, camera);
                  });
              return o;
          },
          py::arg("volume"), py::kw_only(), py::arg("features") = py::none(), py::arg("neighbourhood") = FeatureParams{}.neighbourhood,
          py::arg("entropy_bins") = FeatureParams{}.entropy_bins, py::arg("normalization") = ClusterParams{}.normalization,
          py::arg("background_threshold") = py::none(), py::arg("background_removal") = BackgroundParams{}.enabled, py::arg("som") = SomParams{}.size,
          py::arg("epochs") = SomParams{}.epochs, py::arg("sample") = ClusterParams{}.sample_fraction, py::arg("mode") = som_mode_name(SomParams{}.mode), py::arg("init") = "pca",
          py::arg("clusters") = ClusterParams{}.clusters, py::arg("second_level") = second_level_name(ClusterParams{}.second_level), py::arg("refine_centres") = ClusterParams{}.centre_refinement,
          py::arg("alpha") = OverviewParams{}.alpha, py::arg("beta") = OverviewParams{}.beta,
          py::arg("overview_style") = name_of(OverviewParams{}.style), py::arg("importance") = ClusterVisibilityParams{}.importance,
          py::arg("size_floor") = ClusterVisibilityParams{}.size_floor, py::arg("labels") = py::none(), py::arg("overview") = false,
          py::arg("size") = py::make_tuple(512, 512), py::arg("view") = py::none(), py::arg("azimuth") = CameraSpec{}.azimuth_deg,
          py::arg("elevation") = CameraSpec{}.elevation_deg, py::arg("up") = py::none(), py::arg("flip") = std::vector<std::string>{},
          py::arg("seed") = ClusterParams{}.seed, py::arg("progress") = py::none(), kClusterDoc);
}

}  // namespace vistf::python
