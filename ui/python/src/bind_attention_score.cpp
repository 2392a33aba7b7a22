// vistf.attention.score: `vistf attention score`'s saliency-benchmark metrics of a saliency map
// against fixations (compute/attention: saliency_scores), with the CLI's option names.
#include <algorithm>
#include <filesystem>

#include <pybind11/stl.h>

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
  all_images    pool the fixations of every stimulus in the files
  metrics       "all", or a list / comma-separated string of the names above
  fixation_map  the continuous map for cc, sim, kl (path or array); None: built as fixmap builds it
  baseline      information gain's baseline map; None: the fixation map of the other stimuli
  seed          of the random AUCs
  splits        of the random AUCs, 1..100000

Returns {"metrics": {name: value}, "skipped": {name: why}, "fixations", "stimulus", "grid",
"fixated_pixels", "other_stimuli"} and "ig_baseline" when the other stimuli were ig's baseline.

)";

std::vector<std::string> metrics_argument(const py::object& metrics) {
    std::vector<std::string> parts;
    if (py::isinstance<py::str>(metrics)) {
        const std::string text = metrics.cast<std::string>();
        if (text == "all") return {std::begin(attention::kSaliencyMetricNames), std::end(attention::kSaliencyMetricNames)};
        for (const auto& t : text::split(text, ", ")) parts.emplace_back(t);
    } else {
        for (const auto& m : metrics) parts.push_back(py::str(m));
    }
    std::vector<std::string> wanted;
    for (const auto& part : parts) {
        const std::string name = text::lower(part);
        if (std::find(std::begin(attention::kSaliencyMetricNames), std::end(attention::kSaliencyMetricNames), name) == std::end(attention::kSaliencyMetricNames))
            throw py::value_error("metrics: unknown metric \"" + name + "\" (auc_judd, auc_judd_jitter, auc_borji, auc_shuffled, nss, cc, sim, kl, ig, or \"all\")");
        wanted.push_back(name);
    }
    return wanted;
}

}  // namespace

void bind_attention_score(py::module_& a) {
    a.def("score",
          [](const py::object& saliency_arg, const py::object& fixations, const py::object& image, bool all_images, const py::object& metrics_arg,
             const py::object& fixation_map_arg, const py::object& baseline_arg, std::int64_t seed, int splits, const std::string& stimulus_msg,
             const std::optional<std::string>& stimulus_arg, const std::string& eye, const std::optional<std::array<double, 2>>& offset, double scale,
             bool zero_based, const std::string& weighting, double cutoff) {
              const attention::AttentionParams p = fixation_params(fixations, stimulus_msg, stimulus_arg, eye, offset, scale, zero_based, weighting, cutoff);
              const std::vector<std::string> wanted = metrics_argument(metrics_arg);
              if (seed < 0) throw InvalidParameter("seed", seed, "0..9223372036854775807");
              if (splits < 1 || splits > 100000) throw InvalidParameter("splits", splits, "1..100000");
              attention::Map sal;
              if (is_path(saliency_arg)) {
                  bool colour = false;
                  const std::string path = path_string(saliency_arg);
                  sal = attention::read_grey_map_noting_colour(path, colour);
                  if (colour)
                      warn_all({"saliency " + path + " is a colour picture (its red, green and blue differ); a saliency map is grey, so it is read as the "
                                "mean of its channels. Is it the stimulus itself?"});
              } else {
                  sal = attention_map_argument(saliency_arg, "saliency");
              }
              int w = sal.width, h = sal.height;
              std::string stimulus = p.selection.stimulus;
              if (!image.is_none()) {
                  if (!is_path(image)) throw py::value_error("image must be the stimulus's path");
                  const std::string path = path_string(image);
                  const auto stim = attention::read_rgb_image(path);
                  w = stim.width;
                  h = stim.height;
                  if (stimulus.empty()) stimulus = std::filesystem::path(path).filename().string();
              }
              const auto recordings = attention::read_fixation_files(p.fixation_files, p.stimulus_msg, p.zero_based);
              warn_recordings(recordings);
              if (stimulus.empty() && !all_images) {
                  // Pooling the fixations of several stimuli against one saliency map is rarely meant.
                  const auto names = attention::named_stimuli(recordings);
                  if (names.size() > 1)
                      throw py::value_error("score: the fixation files hold " + std::to_string(names.size()) + " stimuli (" + *names.begin() +
                                            ", ...); name one with image= or stimulus=, or pool them all with all_images=True");
              }
              attention::SelectionOptions selection = p.selection;
              selection.stimulus = stimulus;
              const auto sel = attention::select_fixations(recordings, w, h, selection);
              attention::require_fixations(sel, stimulus);
              const attention::Map fixated = attention::binary_fixation_map(sel);
              const attention::Map fc =
                  fixation_map_arg.is_none() ? attention::fixation_map(sel, p.weighting, p.cutoff_cycles) : attention_map_argument(fixation_map_arg, "fixation_map");
              if (!fc.same_size(fixated))
                  throw py::value_error("fixation_map is " + std::to_string(fc.width) + " x " + std::to_string(fc.height) + ", the grid " + std::to_string(w) + " x " +
                                        std::to_string(h));
              std::size_t other_stimuli = 0;
              const attention::Map other = attention::other_stimuli_fixations(recordings, stimulus, w, h, p.selection, other_stimuli);
              std::optional<attention::Map> baseline;
              if (!baseline_arg.is_none() && std::find(wanted.begin(), wanted.end(), "ig") != wanted.end()) baseline = attention_map_argument(baseline_arg, "baseline");
              const auto scores = run_released(py::none(), [&](const Progress&) {
                  return attention::saliency_scores(wanted, {&sal, &fixated, &fc, &other, other_stimuli, baseline ? &*baseline : nullptr, p.cutoff_cycles, splits,
                                                             static_cast<std::uint64_t>(seed)});
              });
              py::dict d;
              d["metrics"] = scores.metrics;
              d["skipped"] = scores.skipped;
              if (!scores.ig_baseline.empty()) d["ig_baseline"] = scores.ig_baseline;
              d["fixations"] = std::make_shared<attention::SelectedFixations>(sel);
              d["stimulus"] = stimulus;
              d["grid"] = std::array<int, 2>{w, h};
              d["fixated_pixels"] = attention::sum(fixated);
              d["other_stimuli"] = other_stimuli;
              return d;
          },
          py::arg("saliency"), py::arg("fixations"), py::kw_only(), py::arg("image") = py::none(), py::arg("all_images") = false, py::arg("metrics") = "all",
          py::arg("fixation_map") = py::none(), py::arg("baseline") = py::none(), py::arg("seed") = 1, py::arg("splits") = 100, VISTF_FIXATION_ARGS,
          (std::string(kScoreDoc) + kFixationKeywordsDoc).c_str());
}

}  // namespace vistf::python
