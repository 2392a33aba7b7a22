// vistf.ClusterSession and vistf.structures: `vistf structures`'s showing, editing, saving and
// fusing of a clustering session's clusters (compute/cluster: apply_structures), with the
// CLI's option names.
#include <filesystem>
#include <stdexcept>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "compute/cluster/cluster_outputs.hpp"
#include "compute/cluster/structures.hpp"
#include "engine/io/volume_reader.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"
#include "ui/python/src/arrays.hpp"
#include "ui/python/src/bindings.hpp"
#include "ui/python/src/cluster_tables.hpp"
#include "ui/python/src/method_args.hpp"
#include "ui/python/src/python_progress.hpp"
#include "ui/python/src/session.hpp"

namespace py = pybind11;

namespace vistf::python {

py::array ids_array(const std::vector<std::uint16_t>& ids, const std::array<std::size_t, 3>& dims) {
    if (ids.size() != dims[0] * dims[1] * dims[2])
        throw std::logic_error("internal error: " + std::to_string(ids.size()) + " cluster ids for a grid of " + std::to_string(dims[0] * dims[1] * dims[2]) + " voxels");
    py::array_t<std::uint16_t> a({static_cast<py::ssize_t>(dims[2]), static_cast<py::ssize_t>(dims[1]), static_cast<py::ssize_t>(dims[0])});
    std::copy(ids.begin(), ids.end(), a.mutable_data());
    return a;
}

py::list cluster_table(const ClusterSession& s) {
    py::list list;
    for (int i = 0; i < s.centres.k; ++i) {
        py::dict d;
        d["id"] = i + 1;
        d["size"] = s.clusters[i].voxels;
        d["mean_intensity"] = s.clusters[i].mean_intensity;
        d["mean_gradient"] = s.clusters[i].mean_gradient;
        d["weight"] = s.centres.weights[i];
        list.append(d);
    }
    return list;
}

py::list structure_table(const ClusterSession& s) {
    py::list list;
    for (const auto& st : s.structures) {
        py::dict d;
        d["name"] = st.name;
        std::vector<int> ids;
        for (const int c : st.clusters) ids.push_back(c + 1);
        d["clusters"] = ids;
        d["rgb"] = st.rgb;
        d["opacity"] = st.opacity;
        list.append(d);
    }
    return list;
}

py::list style_table(const std::vector<ClusterStyle>& styles) {
    py::list list;
    for (const auto& s : styles) {
        py::dict d;
        d["rgb"] = s.rgb;
        d["opacity"] = s.opacity;
        list.append(d);
    }
    return list;
}

namespace {

const char* const kStructuresDoc = R"(structures(session, *, volume=None, show=None, color=None, opacity=None, weight=None,
           with_=None, save_structure=None, fuse=None, highlight=True, size=(512, 512),
           view=None, azimuth=30, elevation=20, up=None, flip=(), progress=None) -> StructuresResult

Renders clusters of a session made by vistf.cluster, edits a cluster's weight, saves and fuses
structures, as ``vistf structures``. ``session`` is a ClusterSession (edited in place; save it
with session.save) or SESSION.json's path (written back, atomically, when the edit or a saved
structure changes it, as the CLI does). The edit works on a copy that replaces the session
only when the call succeeds: a call that raises (a bad keyword, Ctrl-C, an exception of the
progress callback) leaves it as it was, and other threads see it before or after the edit,
never half edited (of two edits of one session at once, the one that ends last stays).
Without show or fuse every cluster is shown in its overview colour and opacity. The keywords are the CLI's options:

  volume          the session's volume (vistf.Volume or path); None: read again from the path
                  the session names (vistf.InputError for a session made from an array)
  show            cluster ids to show (1..k, as in the session)
  color           one (r, g, b) in [0, 1] for the shown clusters (default: their own)
  opacity         one opacity in [0, 1] for them (default: their own)
  weight          (cluster id, weight in (0, 1e6]) against the clusters of with_ (required
                  with it; ``with`` is Python's): raising it draws their voxels to the cluster,
                  lowering it sends its voxels to the nearest of them (Algorithm 1)
  save_structure  save the shown clusters with that colour and opacity under this name
  fuse            names of saved structures also shown, each in its own style
  highlight       False: render a weight edit's picture as without one (--no-highlight)
  size            (width, height), 16..8192 pixels a side
  view            "+x" "-x" "+y" "-y" "+z" "-z": the camera on that side; None: orbit
  azimuth         degrees about +z (0 = on +x), [-360, 360]
  elevation       degrees above the xy plane, [-90, 90]
  up              the grid axis that points up (+x ... -z); None: the file's orientation
  flip            grid axes to mirror ("x", "y", "z")
  progress        None or callable(stage, fraction)

Out-of-range ids or unknown structure names raise ValueError naming the keyword.)";

struct StructuresOutput {
    std::shared_ptr<ClusterSession> session;
    StructureOutcome outcome;
    RgbaImage image;
    std::optional<std::string> written;
};

// What apply_structures and the rendering give for one edited copy of a session.
struct EditedSession {
    ClusterSession session;
    StructureOutcome outcome;
    RgbaImage image;
};

// The library names the CLI's --with "with"; Python's keyword is with_ (`with` is reserved).
template <class F>
auto with_keyword(F&& f) {
    try {
        return f();
    } catch (const InvalidParameter& e) {
        if (e.name() == "with") throw InvalidParameter("with_", e.value(), e.range());
        throw;
    }
}

std::vector<std::string> names_argument(const py::object& names) {
    std::vector<std::string> out;
    if (names.is_none()) return out;
    if (py::isinstance<py::str>(names)) {
        const std::string list = names.cast<std::string>();
        for (const auto& n : text::split(list, ",")) out.emplace_back(n);
        return out;
    }
    for (const auto& n : names) out.push_back(py::str(n));
    return out;
}

py::list moved_by_cluster(const StructuresOutput& o) {
    py::list list;
    const auto& oc = o.outcome;
    for (const int i : oc.edited_clusters) {
        py::dict d;
        d["id"] = i + 1;
        d["voxels_before"] = oc.voxels_before[i];
        d["voxels_after"] = oc.voxels_after[i];
        d["gained"] = oc.voxels_gained[i];
        d["lost"] = oc.voxels_lost[i];
        list.append(d);
    }
    return list;
}

}  // namespace

void bind_structures(py::module_& m) {
    py::class_<ClusterSession, std::shared_ptr<ClusterSession>>(
        m, "ClusterSession",
        "A clustering session (SESSION.json with SESSION.som.bin and SESSION.ids.bin): what vistf.cluster made and vistf.structures "
        "shows and edits. ClusterSession.load(path) reads one; save(path) writes it (the sidecars beside it), atomically.")
        .def_static("load", [](const std::filesystem::path& path) { return std::make_shared<ClusterSession>(load_session(path)); }, py::arg("path"),
                    "Reads SESSION.json and its sidecars; OSError (vistf.InputError) naming the file for a missing, truncated or inconsistent one.")
        .def("save", [](const ClusterSession& s, const std::filesystem::path& path) { save_session(path, s); }, py::arg("path"),
             "Writes SESSION.json and its sidecars (SESSION.som.bin, SESSION.ids.bin), each atomically.")
        .def_property_readonly("input", [](const ClusterSession& s) { return s.input; }, "The volume's absolute path.")
        .def_property_readonly("dims", [](const ClusterSession& s) { return s.dims; })
        .def_property_readonly("k", [](const ClusterSession& s) { return s.centres.k; }, "Clusters.")
        .def_property_readonly("clusters", &cluster_table, "Per cluster: id (1..k, as structures(show=...) takes it), size, mean_intensity, mean_gradient, weight.")
        .def_property_readonly("structures", &structure_table, "The saved structures: name, clusters (ids), rgb, opacity.")
        .def_property_readonly("overview_styles", [](const ClusterSession& s) { return style_table(s.overview); })
        .def_property_readonly("ids", [](const ClusterSession& s) { return ids_array(s.ids, s.dims); }, "(z, y, x) uint16: 0 background, else the cluster id.")
        .def_property_readonly("nonbackground_voxels", [](const ClusterSession& s) { return s.nonbackground_voxels; })
        .def_property_readonly("background_rule", [](const ClusterSession& s) { return s.background_rule; })
        .def_property_readonly("background_threshold", [](const ClusterSession& s) { return s.background_threshold; })
        .def_property_readonly("seed", [](const ClusterSession& s) { return s.seed; })
        .def("__repr__", [](const ClusterSession& s) { return "<vistf.ClusterSession " + std::to_string(s.centres.k) + " clusters of " + s.input + ">"; });

    py::class_<StructuresOutput, std::shared_ptr<StructuresOutput>>(m, "StructuresResult", "What structures showed and changed.")
        .def_property_readonly("image", [](const StructuresOutput& o) { return image_array(o.image); }, "The rendering, (height, width, 4) uint8.")
        .def_property_readonly("session", [](const StructuresOutput& o) { return o.session; })
        .def_property_readonly("moved_voxels", [](const StructuresOutput& o) { return o.outcome.moved_voxels; }, "Voxels the weight edit moved.")
        .def_property_readonly("moved_by_cluster", &moved_by_cluster,
                               "The edited clusters: id, voxels_before, voxels_after, gained, lost (the CLI report's moved_by_cluster).")
        .def_property_readonly("moved_voxels_highlighted", [](const StructuresOutput& o) { return o.outcome.highlight_moved && !o.outcome.moved.empty(); })
        .def_property_readonly("shown_clusters", [](const StructuresOutput& o) {
            std::vector<int> shown;
            for (const int c : o.outcome.shown_clusters) shown.push_back(c + 1);
            return shown;
        }, "Ids of the clusters shown.")
        .def_property_readonly("styles", [](const StructuresOutput& o) { return style_table(o.outcome.styles); }, "Per cluster as shown (opacity 0: hidden).")
        .def_property_readonly("session_changed", [](const StructuresOutput& o) { return o.outcome.session_changed; },
                               "Weights, ids or structures changed (the CLI writes the session back).")
        .def_property_readonly("written", [](const StructuresOutput& o) { return o.written; }, "The session file written back, or None.");

    m.def("structures",
          [](const py::object& session_arg, const py::object& volume_arg, const std::optional<std::vector<std::int64_t>>& show,
             const std::optional<std::array<double, 3>>& color, std::optional<double> opacity, const std::optional<std::pair<std::int64_t, double>>& weight,
             const std::optional<std::vector<std::int64_t>>& with, const std::optional<std::string>& save_structure, const py::object& fuse, bool highlight,
             const py::object& size, const std::optional<std::string>& view, double azimuth, double elevation,
             const std::optional<std::string>& up, const std::vector<std::string>& flip, py::object progress) {
              StructureRequest req;
              if (show) req.show = cluster_indices(*show, "show");
              if (color) req.rgb = std::array<float, 3>{static_cast<float>((*color)[0]), static_cast<float>((*color)[1]), static_cast<float>((*color)[2])};
              if (opacity) req.opacity = static_cast<float>(*opacity);
              req.weight = with_keyword([&] { return weight_edit(weight, with); });
              req.fuse = names_argument(fuse);
              req.save_as = save_structure;
              req.highlight_edit = highlight;
              validate(req);  // before the volume is read
              const auto wh = size_argument(size);

              auto o = std::make_shared<StructuresOutput>();
              std::optional<std::filesystem::path> session_path;
              if (py::isinstance<ClusterSession>(session_arg)) {
                  o->session = session_arg.cast<std::shared_ptr<ClusterSession>>();
              } else if (is_path(session_arg)) {
                  session_path = path_string(session_arg);
                  o->session = std::make_shared<ClusterSession>(load_session(*session_path));
              } else {
                  throw py::value_error("session must be a vistf.ClusterSession or SESSION.json's path");
              }
              const std::string session_name = session_path ? session_path->string() : std::string("the session");
              const std::shared_ptr<Volume> volume =
                  volume_argument(volume_arg.is_none() ? py::cast(session_volume_path(*o->session, session_name)) : volume_arg, "volume");
              const CameraSpec camera = camera_argument(view, azimuth, elevation, up, flip, *volume);
              // The session object is Python's (ClusterResult.session is the same one): it is
              // read and written only with the GIL held. The work edits a copy made here, with
              // the GIL, and the copy replaces it below, with the GIL, once all has succeeded.
              // (A session read from a path is no one else's: moved, not copied.)
              ClusterSession copy = session_path ? std::move(*o->session) : *o->session;
              EditedSession edited = with_keyword([&] {
                  return run_released(progress, [&](const Progress& p) {
                      EditedSession e{std::move(copy), {}, {}};
                      e.outcome = apply_structures(context(), *volume, e.session, req, p);
                      p.throw_if_cancelled("structures");  // before the rendering, so that Ctrl-C stops it too
                      e.image = render_label_view(context(), *volume, [&](double step) { return structure_label_hook(e.session, e.outcome, step); }, wh, camera);
                      return e;
                  });
              });
              if (edited.outcome.session_changed && session_path) {
                  save_session(*session_path, edited.session);
                  o->written = session_path->string();
              }
              o->outcome = std::move(edited.outcome);
              o->image = std::move(edited.image);
              if (o->outcome.session_changed || session_path) *o->session = std::move(edited.session);
              return o;
          },
          py::arg("session"), py::kw_only(), py::arg("volume") = py::none(), py::arg("show") = py::none(), py::arg("color") = py::none(),
          py::arg("opacity") = py::none(), py::arg("weight") = py::none(), py::arg("with_") = py::none(), py::arg("save_structure") = py::none(),
          py::arg("fuse") = py::none(), py::arg("highlight") = StructureRequest{}.highlight_edit, py::arg("size") = py::make_tuple(512, 512),
          py::arg("view") = py::none(), py::arg("azimuth") = CameraSpec{}.azimuth_deg, py::arg("elevation") = CameraSpec{}.elevation_deg,
          py::arg("up") = py::none(), py::arg("flip") = std::vector<std::string>{}, py::arg("progress") = py::none(), kStructuresDoc);
}

}  // namespace vistf::python
