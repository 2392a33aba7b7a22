// vistf.attention.score: `vistf attention score`'s saliency-benchmark metrics of a saliency map
// against fixations (compute/attention: saliency_scores), with the CLI's option names.
#include <algorithm>
#include <filesystem>

#include <pybind11/stl.h>

#include "compute/attention/attention_score.hpp"
#include "compute/attention/fixation_map.hpp"
#include "compute/attention/image_files.hpp"
#include "compute/attention/saliency_scores.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"
#include "ui/python/src/attention_args.hpp"
#include "ui/python/src/bindings.hpp"
#include "ui/python/src/method_args.hpp"
#include "ui/python/src/python_progress.hpp"

namespace py = pybind11;

namespace vistf::python {

namespace {

const char* const kScoreDoc = R"(score(saliency, fixations, *, image=None, all_images=False, metrics="all", fixation_map=None,
      baseline=None, seed=1, splits=100, <fixation keywords>) -> dict

``vistf attention score``: the MIT saliency-benchmark metrics of ``saliency`` (a map's path or a
(height, width) array) against the fixations: auc_judd (no jitter), auc_judd_jitter,
auc_borji, auc_shuffled, nss, cc, sim, kl, ig.

  image         the stimulus (path): its size is the grid and its name picks the trials;
                None: the saliency map's size, and stimulus= (or all_images) picks them
  all_images    pool the fixations of every stimulus in the files (on image's grid, if given;
                not with stimulus=, which names one; a name is a file name with its extension)
  metrics       "all", or a list / comma-separated string of the names above
  fixation_map  the continuous map for cc, sim, kl (path or array); None: built as fixmap builds it
  baseline      information gain's baseline map; None: the fixation map of the other stimuli
  seed          of the random AUCs (auc_borji, auc_shuffled)
  splits        of the random AUCs, 1..100000

Returns {"metrics": {name: value}, "skipped": {name: why}, "fixations", "stimulus", "grid",
"fixated_pixels", "other_stimuli"} and "ig_baseline" when the other stimuli were ig's baseline.

)";

std::vector<std::string> metrics_argument(const py::object& metrics) {
    if (py::isinstance<py::str>(metrics)) return attention::saliency_metric_names(metrics.cast<std::string>());
    std::vector<std::string> names;
    for (const auto& m : metrics) names.push_back(py::str(m));
    return attention::saliency_metric_names(names);
}

}  // namespace

void bind_attention_score(py::module_& a) {
    a.def("score",
          [](const py::object& saliency_arg, const py::object& fixations, const py::object& image, bool all_images, const py::object& metrics_arg,
             const py::object& fixation_map_arg, const py::object& baseline_arg, std::int64_t seed, int splits, const std::string& stimulus_msg,
             const std::optional<std::string>& stimulus_arg, const std::string& eye, const std::optional<std::array<double, 2>>& offset, double scale,
             bool zero_based, const std::string& weighting, double cutoff) {
              const attention::AttentionParams p = fixation_params(fixations, stimulus_msg, stimulus_arg, eye, offset, scale, zero_based, weighting, cutoff);
              if (seed < 0) throw InvalidParameter("seed", seed, "0..9223372036854775807");
              attention::ScoreParams sp;
              sp.metrics = metrics_argument(metrics_arg);
              sp.selection = p.selection;
              sp.all_images = all_images;
              sp.weighting = p.weighting;
              sp.cutoff_cycles = p.cutoff_cycles;
              sp.splits = splits;
              sp.seed = static_cast<std::uint64_t>(seed);
              std::vector<std::string> warnings;
              const attention::Map sal = is_path(saliency_arg) ? attention::read_saliency_map(path_string(saliency_arg), warnings)
                                                               : attention_map_argument(saliency_arg, "saliency");
              warn_all(warnings);
              if (!image.is_none()) {
                  if (!is_path(image)) throw py::value_error("image must be the stimulus's path");
                  const std::string path = path_string(image);
                  const auto stim = attention::read_rgb_image(path);
                  sp.image_size = {stim.width, stim.height};
                  sp.image_name = std::filesystem::path(path).filename().string();
              }
              const auto recordings = attention::read_fixation_files(p.fixation_files, p.stimulus_msg, p.zero_based);
              warn_recordings(recordings);
              const std::optional<attention::Map> fc =
                  fixation_map_arg.is_none() ? std::nullopt : std::optional<attention::Map>(attention_map_argument(fixation_map_arg, "fixation_map"));
              const std::optional<attention::Map> baseline = !baseline_arg.is_none() && attention::takes_baseline(sp.metrics)
                                                                 ? std::optional<attention::Map>(attention_map_argument(baseline_arg, "baseline"))
                                                                 : std::nullopt;
              const std::string fc_file = is_path(fixation_map_arg) ? path_string(fixation_map_arg) : "";
              const attention::ScoreResult r = run_released(py::none(), [&](const Progress&) {
                  return attention::score_saliency({sal, recordings, fc ? &*fc : nullptr, fc_file, baseline ? &*baseline : nullptr}, sp);
              });
              const auto& scores = r.scores;
              py::dict d;
              d["metrics"] = scores.metrics;
              d["skipped"] = scores.skipped;
              if (!scores.ig_baseline.empty()) d["ig_baseline"] = scores.ig_baseline;
              d["fixations"] = std::make_shared<attention::SelectedFixations>(r.fixations);
              d["stimulus"] = r.stimulus;
              d["grid"] = std::array<int, 2>{r.width, r.height};
              d["fixated_pixels"] = r.fixated_pixels;
              d["other_stimuli"] = r.other_stimuli;
              return d;
          },
          py::arg("saliency"), py::arg("fixations"), py::kw_only(), py::arg("image") = py::none(), py::arg("all_images") = false, py::arg("metrics") = "all",
          py::arg("fixation_map") = py::none(), py::arg("baseline") = py::none(), py::arg("seed") = 1, py::arg("splits") = 100, VISTF_FIXATION_ARGS,
          (std::string(kScoreDoc) + kFixationKeywordsDoc).c_str());
}

}  // namespace vistf::python
