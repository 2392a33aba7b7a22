// vistf.attention: `vistf attention fixmap|aoi|rank|saliency` (compute/attention), with the
// CLI's option names; results save what the CLI writes (16-bit maps, overlays, tables).
#include <filesystem>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "compute/attention/aoi.hpp"
#include "compute/attention/attention_pictures.hpp"
#include "compute/attention/attention_analysis.hpp"
#include "compute/attention/fixation_map.hpp"
#include "compute/attention/image_files.hpp"
#include "compute/attention/itti_koch.hpp"
#include "compute/attention/ranking.hpp"
#include "engine/util/atomic_file.hpp"
#include "engine/util/errors.hpp"
#include "ui/python/src/attention_args.hpp"
#include "ui/python/src/bindings.hpp"
#include "ui/python/src/method_args.hpp"
#include "ui/python/src/python_progress.hpp"

namespace py = pybind11;

namespace vistf::python {

const char* const kFixationKeywordsDoc = R"(Fixation keywords (as the CLI's fixation options):
  fixations        EyeLink ASC files (plain or .gz) or CSV lists (image,subject,x,y[,duration_ms][,eye]):
                   one path or a list
  stimulus_msg     ASC message naming a trial's stimulus, e.g. "IMAGE %s"; "": all trials count
  stimulus         use the trials that showed this image (by file name); None: the image's name
  eye              "left", "right", "both" or "dominant"
  stimulus_offset  (x, y): screen position of the stimulus's top-left corner; None: centred on
                   the screen the recording gives (0, 0 for CSV lists)
  stimulus_scale   screen pixels per stimulus pixel, [1e-6, 1e6]
  zero_based       CSV positions are 0-based (default 1-based, as MATLAB and OSIE)
  weighting        "participants" (the MIT benchmark's) or "duration"
  cutoff           Gaussian low-pass cut-off in cycles per image, [0.01, 10000]
Fixations outside the stimulus are dropped and counted; the readers' warnings are UserWarnings.)";

attention::AttentionParams fixation_params(const py::object& fixations, const std::string& stimulus_msg, const std::optional<std::string>& stimulus,
                                           const std::string& eye, const std::optional<std::array<double, 2>>& stimulus_offset, double stimulus_scale,
                                           bool zero_based, const std::string& weighting, double cutoff) {
    attention::AttentionParams p;
    if (is_path(fixations)) p.fixation_files.push_back(path_string(fixations));
    else
        for (const auto& f : fixations) p.fixation_files.push_back(path_string(f));
    p.stimulus_msg = stimulus_msg;
    p.zero_based = zero_based;
    p.selection.eye = attention::parse_eye_choice(eye);
    if (stimulus) p.selection.stimulus = *stimulus;
    if (stimulus_offset) {
        if (!std::isfinite((*stimulus_offset)[0]) || !std::isfinite((*stimulus_offset)[1])) throw py::value_error("stimulus_offset must be finite (x, y) screen pixels");
        p.selection.placement.offset_x = (*stimulus_offset)[0];
        p.selection.placement.offset_y = (*stimulus_offset)[1];
    }
    p.selection.placement.scale = stimulus_scale;
    p.weighting = attention::parse_fixation_weighting(weighting);
    p.cutoff_cycles = cutoff;
    if (p.fixation_files.empty()) throw py::value_error("fixations must name at least one fixation file");
    attention::validate(p);
    return p;
}

void warn_recordings(const std::vector<io::GazeRecording>& recordings) {
    for (const auto& rec : recordings) warn_all(rec.warnings);
}

py::list recordings_table(const std::vector<io::GazeRecording>& recordings) {
    py::list list;
    for (const auto& r : recordings) {
        py::dict d;
        d["file"] = r.source;
        d["trials"] = r.trials.size();
        d["fixations"] = r.fixations.size();
        d["screen"] = std::array<int, 2>{r.screen_width, r.screen_height};
        d["warnings"] = r.warnings;
        list.append(d);
    }
    return list;
}

py::dict quality_dict(const attention::AttentionQuality& q) {
    py::list aois;
    for (const auto& a : q.aois) {
        py::dict d;
        d["name"] = a.name;
        d["importance"] = a.importance;
        d["ap"] = a.ap;
        d["pixels"] = a.pixels;
        aois.append(d);
    }
    py::dict d;
    d["aois"] = aois;
    d["ap_outside"] = q.ap_outside;
    d["q"] = q.quality;
    return d;
}

namespace {

py::dict counts_dict(const attention::FixationCounts& c) {
    py::dict d;
    d["read"] = c.read;
    d["used"] = c.used;
    d["dropped"] = c.dropped;
    return d;
}

// What fixmap found, with the stimulus its overlay is drawn on.
struct FixmapOutput {
    attention::AttentionResult result;
    attention::RgbImage stimulus;
    std::string stimulus_name;
};

}  // namespace

void bind_attention(py::module_& a) {
    py::class_<attention::SelectedFixations, std::shared_ptr<attention::SelectedFixations>>(a, "Fixations",
                                                                                             "The fixations kept on one stimulus, and what was read, used and dropped.")
        .def_property_readonly("width", [](const attention::SelectedFixations& s) { return s.width; })
        .def_property_readonly("height", [](const attention::SelectedFixations& s) { return s.height; })
        .def_property_readonly("read", [](const attention::SelectedFixations& s) { return s.total.read; })
        .def_property_readonly("used", [](const attention::SelectedFixations& s) { return s.total.used; })
        .def_property_readonly("dropped", [](const attention::SelectedFixations& s) { return s.total.dropped; })
        .def_property_readonly("dropped_by_reason", [](const attention::SelectedFixations& s) { return s.dropped_by_reason; })
        .def_property_readonly("per_eye", [](const attention::SelectedFixations& s) {
            py::dict d;
            for (const auto& [eye, c] : s.per_eye) d[py::str(eye)] = counts_dict(c);
            return d;
        })
        .def_property_readonly("per_trial", [](const attention::SelectedFixations& s) {
            py::list list;
            for (const auto& t : s.per_trial) {
                py::dict d = counts_dict(t.counts);
                d["source"] = t.source;
                d["trial"] = t.trial;
                d["subject"] = t.subject;
                d["stimulus"] = t.stimulus;
                list.append(d);
            }
            return list;
        })
        .def_property_readonly("participants", [](const attention::SelectedFixations& s) { return s.participants; })
        .def_property_readonly("notes", [](const attention::SelectedFixations& s) { return s.notes; })
        .def_property_readonly("points", [](const attention::SelectedFixations& s) {
            py::array_t<double> p({static_cast<py::ssize_t>(s.points.size()), py::ssize_t{4}});
            auto m = p.mutable_unchecked<2>();
            for (std::size_t i = 0; i < s.points.size(); ++i) {
                m(i, 0) = s.points[i].x;
                m(i, 1) = s.points[i].y;
                m(i, 2) = s.points[i].duration_ms;
                m(i, 3) = s.points[i].participant;
            }
            return p;
        }, "(n, 4): x, y (0-based stimulus pixels), duration_ms, participant index.")
        .def("binary_map", [](const attention::SelectedFixations& s) { return attention_map_array(attention::binary_fixation_map(s)); },
             "1 at every fixated pixel, (height, width) float64.")
        .def("summary", [](const attention::SelectedFixations& s, const std::string& stimulus) { return attention::fixation_summary(s, stimulus); },
             py::arg("stimulus"), "The CLI's line: read, used, dropped and why.");

    py::class_<FixmapOutput, std::shared_ptr<FixmapOutput>>(a, "FixmapResult", "What fixmap made: the fixation map and the fixations it is made of.")
        .def_property_readonly("map", [](const FixmapOutput& o) { return attention_map_array(o.result.map); }, "The normalised fixation map, (height, width) float64 in [0, 1].")
        .def_property_readonly("binary", [](const FixmapOutput& o) { return attention_map_array(attention::binary_fixation_map(o.result.fixations)); })
        .def_property_readonly("fixations", [](const FixmapOutput& o) { return std::make_shared<attention::SelectedFixations>(o.result.fixations); })
        .def_property_readonly("fixated_pixels", [](const FixmapOutput& o) { return attention::sum(attention::binary_fixation_map(o.result.fixations)); })
        .def_property_readonly("stimulus", [](const FixmapOutput& o) { return o.stimulus_name; }, "The trials' stimulus name used.")
        .def_property_readonly("recordings", [](const FixmapOutput& o) { return recordings_table(o.result.recordings); })
        .def("overlay", [](const FixmapOutput& o, std::optional<int> width) { return rgb_image_array(attention::map_overlay(o.stimulus, o.result.map, "fixations", width)); },
             py::arg("overlay_width") = py::none(), "The CLI's --overlay picture (--overlay-width shrinks it), (height, width, 4) uint8.")
        .def("save",
             [](const FixmapOutput& o, const std::filesystem::path& path, const std::optional<std::filesystem::path>& overlay,
                const std::optional<int>& overlay_width, const std::optional<std::filesystem::path>& binary) {
                 if (overlay_width && !overlay) throw py::value_error("overlay_width applies to overlay");
                 attention::write_grey16_png(path, o.result.map);
                 std::vector<std::string> written{path.string()};
                 if (overlay) {
                     attention::write_rgb_png(*overlay, attention::map_overlay(o.stimulus, o.result.map, "fixations", overlay_width));
                     written.push_back(overlay->string());
                 }
                 if (binary) {
                     attention::write_grey16_png(*binary, attention::binary_fixation_map(o.result.fixations));
                     written.push_back(binary->string());
                 }
                 return written;
             },
             py::arg("path"), py::kw_only(), py::arg("overlay") = py::none(), py::arg("overlay_width") = py::none(), py::arg("binary") = py::none(),
             "Writes what ``vistf attention fixmap -o PATH [--overlay O] [--overlay-width W] [--binary B]`` writes (16-bit grey PNGs, the "
             "overlay as RGB); returns the paths written.");

    a.def("fixmap",
          [](const py::object& fixations, const py::object& image, const std::string& stimulus_msg, const std::optional<std::string>& stimulus,
             const std::string& eye, const std::optional<std::array<double, 2>>& offset, double scale, bool zero_based, const std::string& weighting,
             double cutoff, py::object progress) {
              attention::AttentionParams p = fixation_params(fixations, stimulus_msg, stimulus, eye, offset, scale, zero_based, weighting, cutoff);
              auto o = std::make_shared<FixmapOutput>();
              o->stimulus = rgb_image_argument(image, "image");
              o->stimulus_name = attention::trial_stimulus(stimulus.value_or(""), is_path(image) ? path_string(image) : "");
              p.selection.stimulus = o->stimulus_name;
              o->result = run_released(progress, [&](const Progress& pr) { return attention::analyse_attention(o->stimulus.width, o->stimulus.height, p, pr); });
              warn_recordings(o->result.recordings);
              return o;
          },
          py::arg("fixations"), py::arg("image"), py::kw_only(), VISTF_FIXATION_ARGS, py::arg("progress") = py::none(),
          (std::string(R"(fixmap(fixations, image, *, <fixation keywords>, progress=None) -> FixmapResult

``vistf attention fixmap``: the fixation map of the MIT benchmark (per-participant binary maps
summed, Gaussian low-pass at ``cutoff`` cycles per image, min-max to [0, 1]) on the stimulus
``image`` (a path, or a (height, width, 3|4) uint8 array with stimulus= naming its trials).

)") + kFixationKeywordsDoc).c_str());

    a.def("aoi",
          [](const py::object& aoi_path, const py::object& map, const py::object& fixations, const py::object& image, const std::string& stimulus_msg,
             const std::optional<std::string>& stimulus, const std::string& eye, const std::optional<std::array<double, 2>>& offset, double scale,
             bool zero_based, const std::string& weighting, double cutoff) {
              if (map.is_none() == fixations.is_none()) throw py::value_error("aoi takes either map or fixations with image");
              if (!is_path(aoi_path)) throw py::value_error("aoi must be an AOI.json's or a mask image's path");
              const std::string aoi_file = path_string(aoi_path);
              if (!map.is_none()) {
                  const auto aois = attention::read_aois(aoi_file);
                  return quality_dict(attention::attention_quality(attention_map_argument(map, "map"), aois));
              }
              if (image.is_none()) throw py::value_error("aoi with fixations needs image");
              attention::AttentionParams p = fixation_params(fixations, stimulus_msg, stimulus, eye, offset, scale, zero_based, weighting, cutoff);
              const auto stim = rgb_image_argument(image, "image");
              p.selection.stimulus = attention::trial_stimulus(stimulus.value_or(""), is_path(image) ? path_string(image) : "");
              p.aoi_file = aoi_file;
              const auto r = run_released(py::none(), [&](const Progress& pr) { return attention::analyse_attention(stim.width, stim.height, p, pr); });
              warn_recordings(r.recordings);
              py::dict d = quality_dict(*r.quality);
              d["fixations"] = std::make_shared<attention::SelectedFixations>(r.fixations);
              return d;
          },
          py::arg("aoi"), py::kw_only(), py::arg("map") = py::none(), py::arg("fixations") = py::none(), py::arg("image") = py::none(), VISTF_FIXATION_ARGS,
          (std::string(R"(aoi(aoi, *, map=None, fixations=None, image=None, <fixation keywords>) -> dict

``vistf attention aoi``: the attention percentage ap per area of interest (eq. 6.1) and the
quality q (eq. 6.2) of a fixation map (``map``: array or path) or of the fixations on
``image``. ``aoi``: AOI.json's path ({"aois": [{"name", "importance", "circle" | "polygon" |
"mask"}]}) or a mask image's. Returns {"aois": [{name, importance, ap, pixels}], "ap_outside",
"q"}, with "fixations" (vistf.attention.Fixations) when made from fixations.

)") + kFixationKeywordsDoc).c_str());

    a.def("write_map", [](const std::filesystem::path& path, const py::object& map) { attention::write_grey16_png(path, attention_map_argument(map, "map")); },
          py::arg("path"), py::arg("map"), "Writes a (height, width) map as the CLI writes maps: a 16-bit grey PNG of its values clamped to [0, 1], atomically.");
    a.def("read_map", [](const std::filesystem::path& path) { return attention_map_array(attention::read_grey_map(path)); }, py::arg("path"),
          "A map image as grey in [0, 1] (16-bit PNG value / 65535, 8-bit / 255, colour: the mean of its channels), (height, width) float64.");
    a.def("overlay",
          [](const py::object& image, const py::object& map, const std::string& title, std::optional<int> width) {
              const auto stim = rgb_image_argument(image, "image");
              const auto m = attention_map_argument(map, "map");
              if (m.width != stim.width || m.height != stim.height) throw py::value_error("map must have the image's size");
              return rgb_image_array(attention::map_overlay(stim, m, title, width));
          },
          py::arg("image"), py::arg("map"), py::kw_only(), py::arg("title") = "fixations", py::arg("overlay_width") = py::none(),
          "``map`` on a cold-to-hot scale blended over ``image`` with a colour bar titled ``title``, as the CLI's overlays; (height, width, 4) uint8.");
}

}  // namespace vistf::python
