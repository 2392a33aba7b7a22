// vistf.attention.rank and vistf.attention.saliency: `vistf attention rank|saliency`
// (compute/attention), with the CLI's option names; results save what the CLI writes.
#include <filesystem>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "compute/attention/aoi.hpp"
#include "compute/attention/attention_pictures.hpp"
#include "compute/attention/attention_analysis.hpp"
#include "compute/attention/image_files.hpp"
#include "compute/attention/itti_koch.hpp"
#include "compute/attention/ranking.hpp"
#include "engine/util/atomic_file.hpp"
#include "engine/util/errors.hpp"
#include "engine/render/pictures_beside.hpp"
#include "engine/util/sibling_path.hpp"
#include "ui/python/src/attention_args.hpp"
#include "ui/python/src/bindings.hpp"
#include "ui/python/src/method_args.hpp"
#include "ui/python/src/python_progress.hpp"

namespace py = pybind11;

namespace vistf::python {

namespace {

struct SaliencyOutput {
    attention::IttiKochMaps maps;
    attention::IttiKochParams params;
    attention::RgbImage stimulus;
};

struct RankOutput {
    attention::Ranking ranking;
    std::vector<attention::Aoi> aois;
    std::vector<io::GazeRecording> recordings;
};

// Each image takes the trials that showed it, so rank has no stimulus keyword.
std::string fixation_keywords_but_stimulus() {
    std::string doc = kFixationKeywordsDoc;
    const std::size_t line = doc.find("\n  stimulus ");
    if (line != std::string::npos) doc.erase(line, doc.find('\n', line + 1) - line);
    return doc;
}

}  // namespace

void bind_attention_rank(py::module_& a) {
    py::class_<RankOutput, std::shared_ptr<RankOutput>>(a, "RankResult", "Visualisations of one dataset ranked by q.")
        .def_property_readonly("rows", [](const RankOutput& o) {
            py::list list;
            for (const auto& r : o.ranking.rows) {
                py::dict d = quality_dict(r.quality);
                d["rank"] = r.rank;
                d["image"] = r.image;
                d["fixations_used"] = r.fixations_used;
                d["participants"] = r.participants;
                list.append(d);
            }
            return list;
        }, "Best first: rank, image, q, ap_outside, aois, fixations_used, participants (the CLI report's ranking).")
        .def_property_readonly("markdown", [](const RankOutput& o) { return attention::ranking_markdown(o.ranking.rows); }, "The table the CLI prints.")
        .def_property_readonly("csv", [](const RankOutput& o) { return attention::ranking_csv(o.ranking.rows); })
        .def_property_readonly("images", [](const RankOutput& o) {
            py::list list;
            for (const auto& im : o.ranking.images) {
                py::dict d;
                d["image"] = im.path;
                d["fixations"] = std::make_shared<attention::SelectedFixations>(im.fixations);
                d["map"] = attention_map_array(im.fixation_map);
                list.append(d);
            }
            return list;
        }, "In input order: image, fixations, map (its fixation map).")
        .def("overlays", [](const RankOutput& o) {
            py::dict d;
            for (const auto& [name, picture] : attention::ranked_overlays(o.ranking, o.aois)) d[py::str(name)] = rgb_image_array(picture);
            return d;
        }, "The pictures --overlays DIR writes, by file name, (height, width, 4) uint8.")
        .def("save",
             [](const RankOutput& o, const std::optional<std::filesystem::path>& csv, const std::optional<std::filesystem::path>& markdown,
                const std::optional<std::filesystem::path>& overlays) {
                 if (!csv && !markdown && !overlays) throw py::value_error("save needs csv, markdown or overlays");
                 std::error_code ec;
                 if (overlays && !std::filesystem::is_directory(*overlays, ec)) throw OutputError("overlays: folder " + overlays->string() + " does not exist");
                 std::vector<std::string> written;
                 if (overlays)
                     for (const auto& [name, picture] : attention::ranked_overlays(o.ranking, o.aois)) {
                         const auto path = *overlays / name;
                         attention::write_rgb_png(path, picture);
                         written.push_back(path.string());
                     }
                 if (csv) {
                     write_file_atomically(*csv, attention::ranking_csv(o.ranking.rows));
                     written.push_back(csv->string());
                 }
                 if (markdown) {
                     write_file_atomically(*markdown, attention::ranking_markdown(o.ranking.rows));
                     written.push_back(markdown->string());
                 }
                 return written;
             },
             py::arg("csv") = py::none(), py::kw_only(), py::arg("markdown") = py::none(), py::arg("overlays") = py::none(),
             "Writes what ``vistf attention rank --csv T.csv --markdown T.md --overlays DIR`` writes; returns the paths written.");

    a.def("rank",
          [](const py::object& fixations, const std::vector<std::filesystem::path>& images, const py::object& aoi_path, const std::string& stimulus_msg,
             const std::string& eye, const std::optional<std::array<double, 2>>& offset, double scale, bool zero_based, const std::string& weighting,
             double cutoff, py::object progress) {
              if (images.empty()) throw py::value_error("images must name at least one image");
              if (!is_path(aoi_path)) throw py::value_error("aoi must be an AOI.json's or a mask image's path");
              const attention::AttentionParams p = fixation_params(fixations, stimulus_msg, std::nullopt, eye, offset, scale, zero_based, weighting, cutoff);
              auto o = std::make_shared<RankOutput>();
              o->aois = attention::read_aois(path_string(aoi_path));
              o->recordings = attention::read_fixation_files(p.fixation_files, p.stimulus_msg, p.zero_based);
              warn_recordings(o->recordings);
              std::vector<std::string> paths;
              for (const auto& i : images) paths.push_back(i.string());
              const attention::RankingParams rp{p.selection, p.stimulus_msg, p.weighting, p.cutoff_cycles};
              o->ranking = run_released(progress, [&](const Progress& pr) { return attention::rank_visualizations(o->recordings, paths, o->aois, rp, pr); });
              return o;
          },
          py::arg("fixations"), py::arg("images"), py::arg("aoi"), py::kw_only(), py::arg("stimulus_msg") = "", py::arg("eye") = "dominant",
          py::arg("stimulus_offset") = py::none(), py::arg("stimulus_scale") = attention::Placement{}.scale, py::arg("zero_based") = false,
          py::arg("weighting") = "participants", py::arg("cutoff") = attention::AttentionParams{}.cutoff_cycles, py::arg("progress") = py::none(),
          (std::string(R"(rank(fixations, images, aoi, *, <fixation keywords but stimulus>, progress=None) -> RankResult

``vistf attention rank``: ranks visualisations of one dataset (``images``: their paths) by the
quality q of the attention on the areas of interest (``aoi``: AOI.json's path). Each image's
fixations are the trials that showed it (by file name).

)") + fixation_keywords_but_stimulus()).c_str());

    py::class_<SaliencyOutput, std::shared_ptr<SaliencyOutput>>(a, "SaliencyResult", "Itti-Koch-Niebur saliency and its conspicuity maps.")
        .def_property_readonly("saliency", [](const SaliencyOutput& o) { return attention_map_array(o.maps.saliency); }, "(height, width) float64 in [0, 1], the image's size.")
        .def_property_readonly("intensity", [](const SaliencyOutput& o) { return attention_map_array(o.maps.intensity); }, "Conspicuity at map_level.")
        .def_property_readonly("color", [](const SaliencyOutput& o) { return attention_map_array(o.maps.color); })
        .def_property_readonly("orientation", [](const SaliencyOutput& o) { return attention_map_array(o.maps.orientation); })
        .def("conspicuity", [](const SaliencyOutput& o) {
            py::dict d;
            for (const auto& [suffix, m] : attention::conspicuity_maps(o.maps, o.stimulus.width, o.stimulus.height))
                d[py::str(picture_name(suffix))] = attention_map_array(m);
            return d;
        }, "The conspicuity maps as --conspicuity writes them: at the image's size, min-max to [0, 1].")
        .def("overlay", [](const SaliencyOutput& o) { return rgb_image_array(attention::map_overlay(o.stimulus, o.maps.saliency, "saliency", std::nullopt)); },
             "The CLI's --overlay picture, (height, width, 4) uint8.")
        .def("save",
             [](const SaliencyOutput& o, const std::filesystem::path& path, const std::optional<std::filesystem::path>& overlay, bool conspicuity) {
                 attention::write_grey16_png(path, o.maps.saliency);
                 std::vector<std::string> written{path.string()};
                 if (overlay) {
                     attention::write_rgb_png(*overlay, attention::map_overlay(o.stimulus, o.maps.saliency, "saliency", std::nullopt));
                     written.push_back(overlay->string());
                 }
                 if (conspicuity)
                     for (const auto& [suffix, m] : attention::conspicuity_maps(o.maps, o.stimulus.width, o.stimulus.height)) {
                         const auto p = beside(path, suffix);
                         attention::write_grey16_png(p, m);
                         written.push_back(p.string());
                     }
                 return written;
             },
             py::arg("path"), py::kw_only(), py::arg("overlay") = py::none(), py::arg("conspicuity") = false,
             "Writes what ``vistf attention saliency -o PATH [--overlay O] [--conspicuity]`` writes; returns the paths written.");

    a.def("saliency",
          [](const py::object& image, const std::string& model, int map_level, double border, double blur, const std::array<double, 3>& weights) {
              attention::require_saliency_model(model);
              attention::IttiKochParams p;
              p.map_level = map_level;
              p.border_fraction = border;
              p.blur_fraction = blur;
              p.weight_intensity = weights[0];
              p.weight_color = weights[1];
              p.weight_orientation = weights[2];
              auto o = std::make_shared<SaliencyOutput>();
              o->stimulus = rgb_image_argument(image, "image");
              o->params = p;
              o->maps = run_released(py::none(), [&](const Progress&) { return attention::itti_koch(o->stimulus, p); });
              return o;
          },
          py::arg("image"), py::kw_only(), py::arg("model") = "itti", py::arg("map_level") = attention::IttiKochParams{}.map_level,
          py::arg("border") = attention::IttiKochParams{}.border_fraction, py::arg("blur") = attention::IttiKochParams{}.blur_fraction,
          py::arg("weights") = std::array<double, 3>{1, 1, 1},
          R"(saliency(image, *, model="itti", map_level=3, border=0.1, blur=0, weights=(1, 1, 1)) -> SaliencyResult

``vistf attention saliency``: Itti-Koch-Niebur (1998) saliency of ``image`` (a path, or a
(height, width, 3|4) uint8 array), at the image's size, in [0, 1].

  model      "itti" (the only one)
  map_level  pyramid level of the conspicuity maps, 0..8 (3: 1/8 of the image)
  border     border attenuation, fraction of the larger side, [0, 0.5)
  blur       final Gaussian blur sigma, fraction of the larger side, [0, 1]
  weights    (intensity, colour, orientation) channel weights)");

}

}  // namespace vistf::python
