// vistf.rules.learn and vistf.RuleTemplate: `vistf rules learn`'s rule-enhanced TF (Wang,
// Chapter 5; compute/rules: learn_rules), with the CLI's option names; the template saves
// as RULES.json.
#include <filesystem>
#include <map>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "compute/rules/rule_outputs.hpp"
#include "compute/rules/rule_template.hpp"
#include "compute/rules/rule_tf.hpp"
#include "engine/render/image_io.hpp"
#include "engine/render/pictures_beside.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/sibling_path.hpp"
#include "engine/util/text.hpp"
#include "ui/python/src/arrays.hpp"
#include "ui/python/src/bindings.hpp"
#include "ui/python/src/method_args.hpp"
#include "ui/python/src/python_progress.hpp"
#include "ui/python/src/rule_labels.hpp"
#include "ui/python/src/session.hpp"

namespace py = pybind11;

namespace vistf::python {

namespace {

const char* const kLearnDoc = R"(learn(volume, labels, *, slices=None, axis="z", target_label=None, attributes=None,
      window=(11, 1), value_bins=10, frequency_bins=10, std_window=(5, 5, 3), size_steps=10,
      size_tolerance=0.1, population=100, crossover=0.3, mutation=0.1, stall=30,
      generations=1000, initial_density=0.5, background_threshold=None,
      background_removal=True, seed=0, progress=None) -> RulesLearnResult

``vistf rules learn``: selects, by a genetic algorithm, rules on local frequency distributions
that pick out the target tissue of a few labelled slices, then learns the refinement with the
best Dice on them. ``volume``: a vistf.Volume or a path. The keywords are the CLI's options:

  labels            a label volume on the same grid (vistf.Volume or path), or PNG masks of
                    the slices (a list of paths, or "A.png,B.png"; need slices)
  slices            the labelled slices (a list or "40,60,80"); None with a label volume:
                    three through the target, at 25%, 50%, 75% of its extent along axis
  axis              "x", "y" or "z": the slices' normal
  target_label      target = voxels equal to it (None: every non-zero voxel)
  attributes        None (all four) or a list / comma-separated string of int, gmag, std, size
  window            N or (N, D): local distributions over N x N in the slice and D across
  value_bins        n_v, 2..16
  frequency_bins    n_f, 2..32
  std_window        (A, B, C): the standard deviation's window in x, y, z
  size_steps        feature size: at most this many voxels either way along each line, 1..64
  size_tolerance    ... through voxels within this fraction of the value range, (0, 1]
  population        the GA's population, 2..10000
  crossover         probability that paired children swap a segment, [0, 1]
  mutation          probability that a child is mutated, [0, 1]
  stall             stop when the best fitness is unchanged for this many generations
  generations       at most this many generations, 1..1000000
  initial_density   share of rules each initial genotype selects, (0, 1]
  background_threshold  voxels below it connected to the border are background; None: Otsu
  background_removal    False: keep every voxel (--no-background-removal)
  seed              the GA's seed
  progress          None or callable(stage, fraction)

Parameters out of range raise ValueError naming the keyword; unreadable files OSError.)";

struct LearnOutput {
    LearnResult result;
    std::shared_ptr<RuleTemplate> rules;
    SliceLabels labels;
    std::vector<std::pair<std::string, RgbaImage>> pictures;  ///< learn_pictures, made with the result
};

std::vector<RuleAttribute> attributes_argument(const py::object& attributes) {
    if (attributes.is_none()) return AttributeParams{}.attributes;
    if (py::isinstance<py::str>(attributes)) return parse_attributes(attributes.cast<std::string>());
    std::string list;
    for (const auto& a : attributes) list += (list.empty() ? "" : ",") + py::str(a).cast<std::string>();
    return parse_attributes(list);
}

py::dict refinement_dict(const LearnedRefinement& r) {
    py::dict d;
    d["threshold"] = r.threshold;
    d["sel2d"] = r.sel2d;
    d["labelled_dice"] = r.labelled_dice;
    return d;
}

std::vector<std::string> rule_texts(const RuleTemplate& t) {
    const RuleSpace space = t.space();
    std::vector<std::string> texts;
    for (const Rule& rule : t.rules) texts.push_back(rule_text(space, rule));
    return texts;
}

}  // namespace

std::optional<RuleLabels> rule_labels(const py::object& labels, const py::object& slices_arg, const std::string& axis,
                                      std::optional<double> target_label, const Volume& volume) {
    LabelSource source{.axis = parse_axis(axis), .target_label = target_label};
    if (labels.is_none()) {
        if (!slices_arg.is_none() || target_label) throw py::value_error("slices and target_label go with labels");
        return std::nullopt;
    }
    if (py::isinstance<py::str>(slices_arg)) source.slices = parse_slices(slices_arg.cast<std::string>());
    else if (!slices_arg.is_none()) source.slices = slices_arg.cast<std::vector<std::size_t>>();
    if (py::isinstance<py::list>(labels) || py::isinstance<py::tuple>(labels)) {
        for (const auto& p : labels) {
            source.pngs.emplace_back(path_string(p));
            source.name += (source.name.empty() ? "" : ",") + source.pngs.back().string();
        }
    } else if (py::isinstance<py::str>(labels) && is_png_list(labels.cast<std::string>())) {
        source.name = labels.cast<std::string>();
        for (const auto& p : text::split(source.name, ",")) source.pngs.emplace_back(std::string(p));
    }
    std::shared_ptr<Volume> mask;
    if (source.pngs.empty()) {
        mask = volume_argument(labels, "labels");
        source.name = is_path(labels) ? path_string(labels) : mask->source;
        source.mask = mask.get();
    }
    return vistf::rule_labels(volume, source);
}

void bind_rules(py::module_& rules) {
    py::class_<RuleTemplate, std::shared_ptr<RuleTemplate>>(rules, "RuleTemplate",
                                                            "A learned rule set (RULES.json), reusable on other volumes: RuleTemplate.load(path), save(path).")
        .def_static("load", [](const std::filesystem::path& path) { return std::make_shared<RuleTemplate>(load_rule_template(path)); }, py::arg("path"),
                    "Reads RULES.json; OSError (vistf.InputError) naming the file and field for a malformed one.")
        .def("save", [](const RuleTemplate& t, const std::filesystem::path& path) { save_rule_template(path, t); }, py::arg("path"), "Writes RULES.json atomically.")
        .def("to_json", [](const RuleTemplate& t) { return to_json(t).dump(); }, "RULES.json's text.")
        .def_property_readonly("rules", &rule_texts, "The selected rules in words.")
        .def_property_readonly("attributes", [](const RuleTemplate& t) {
            std::vector<std::string> names;
            for (const auto a : t.attributes.attributes) names.emplace_back(attribute_name(a));
            return names;
        })
        .def_property_readonly("mean_target", [](const RuleTemplate& t) { return t.mean_target; }, "The thesis's refinement threshold.")
        .def_property_readonly("fitness", [](const RuleTemplate& t) { return t.fitness; })
        .def_property_readonly("refinement", [](const RuleTemplate& t) { return t.refinement ? py::object(refinement_dict(*t.refinement)) : py::object(py::none()); },
                               "The learned refinement: threshold (n_fs a voxel needs), sel2d (the heaviest 2-D components kept per slice; "
                               "0: every one) and labelled_dice (its Dice on the labelled slices); None in old templates.")
        .def_property_readonly("target_share", [](const RuleTemplate& t) { return t.training ? py::cast(t.training->target_share) : py::none(); })
        .def_property_readonly("provenance", [](const RuleTemplate& t) { return json_object(t.provenance.dump()); })
        .def("__repr__", [](const RuleTemplate& t) { return "<vistf.rules.RuleTemplate " + std::to_string(t.rules.size()) + " rules>"; });

    py::class_<LearnOutput, std::shared_ptr<LearnOutput>>(rules, "RulesLearnResult", "What rules.learn found: the template, the GA's course, the samples.")
        .def_property_readonly("template", [](const LearnOutput& o) { return o.rules; }, "The RuleTemplate: save it as RULES.json, or give it to rules.apply.")
        .def("save",
             [](const LearnOutput& o, const std::filesystem::path& path, bool pictures) {
                 save_rule_template(path, *o.rules);
                 std::vector<std::string> written{path.string()};
                 if (pictures)
                     for (const auto& p : write_pictures_beside(path, o.pictures)) written.push_back(p);
                 return written;
             },
             py::arg("path"), py::kw_only(), py::arg("pictures") = true,
             "Writes what ``vistf rules learn -o PATH`` writes: the template (RULES.json, atomically) and, with pictures, "
             "PATH_slices.png and PATH_fitness.png; returns the paths written.")
        .def_property_readonly("images", [](const LearnOutput& o) {
            py::dict d;
            for (const auto& [suffix, image] : o.pictures) d[py::str(picture_name(suffix))] = image_array(image);
            return d;
        }, "The pictures save() writes beside RULES.json: 'slices' (the labelled slices, the target outlined) and 'fitness' (the GA's "
           "best and mean fitness per generation), (height, width, 4) uint8.")
        .def_property_readonly("selected_rules", [](const LearnOutput& o) { return rule_texts(*o.rules); })
        .def_property_readonly("best_fitness", [](const LearnOutput& o) { return o.result.ga.best_fitness; })
        .def_property_readonly("fitness_curve", [](const LearnOutput& o) { return o.result.ga.fitness_curve; })
        .def_property_readonly("mean_fitness_curve", [](const LearnOutput& o) { return o.result.ga.mean_curve; })
        .def_property_readonly("generations", [](const LearnOutput& o) { return o.result.ga.generations; })
        .def_property_readonly("evaluations", [](const LearnOutput& o) { return o.result.ga.evaluations; })
        .def_property_readonly("candidates", [](const LearnOutput& o) { return o.result.candidates; })
        .def_property_readonly("target_samples", [](const LearnOutput& o) { return o.result.target_samples; })
        .def_property_readonly("other_samples", [](const LearnOutput& o) { return o.result.other_samples; })
        .def_property_readonly("learning_dice", [](const LearnOutput& o) { return o.result.learning_dice; },
                               "Dice of 'any selected rule fires' against the labels on the labelled slices, before refinement (the "
                               "refined target's Dice is refinement['labelled_dice']).")
        .def_property_readonly("mean_target", [](const LearnOutput& o) { return o.rules->mean_target; })
        .def_property_readonly("refinement", [](const LearnOutput& o) { return refinement_dict(*o.rules->refinement); },
                               "The learned refinement: threshold, sel2d (0: every 2-D component), labelled_dice (the refined target's).")
        .def_property_readonly("target_share", [](const LearnOutput& o) { return o.rules->training->target_share; })
        .def_property_readonly("background_rule", [](const LearnOutput& o) { return o.result.background.rule; })
        .def_property_readonly("nonbackground_voxels", [](const LearnOutput& o) { return o.result.background.foreground_voxels; })
        .def_property_readonly("slices", [](const LearnOutput& o) { return o.labels.slices; })
        .def_property_readonly("axis", [](const LearnOutput& o) { return std::string(1, "xyz"[o.labels.axis]); })
        .def_property_readonly("timings", [](const LearnOutput& o) {
            const auto& t = o.result.timings_s;
            return std::map<std::string, double>{{"background", t.background}, {"attributes", t.attributes}, {"local_distributions", t.distributions},
                                                 {"ga", t.ga}, {"refinement", t.refinement}, {"total", t.total}};
        });

    rules.def("learn",
              [](const py::object& volume_arg, const py::object& labels_arg, const py::object& slices, const std::string& axis,
                 std::optional<double> target_label, const py::object& attributes, const py::object& window_arg, int value_bins, int frequency_bins,
                 const std::array<int, 3>& std_window, int size_steps, double size_tolerance, int population, double crossover, double mutation, int stall,
                 int generations, double initial_density, std::optional<double> background_threshold, bool background_removal, std::int64_t seed,
                 py::object progress) {
                  RuleLearnParams p;
                  p.attributes.attributes = attributes_argument(attributes);
                  const std::vector<int> window = py::isinstance<py::int_>(window_arg) ? std::vector<int>{window_arg.cast<int>()} : window_arg.cast<std::vector<int>>();
                  if (window.size() != 1 && window.size() != 2) throw py::value_error("window must be N or (N, D)");
                  p.frequency.window = window[0];
                  p.frequency.depth = window.size() == 2 ? window[1] : 1;
                  p.frequency.value_bins = value_bins;
                  p.frequency.frequency_bins = frequency_bins;
                  p.attributes.std_window = std_window;
                  p.attributes.size_steps = size_steps;
                  p.attributes.size_tolerance = size_tolerance;
                  p.ga.population = population;
                  p.ga.crossover = crossover;
                  p.ga.mutation = mutation;
                  p.ga.stall = stall;
                  p.ga.max_generations = generations;
                  p.ga.initial_density = initial_density;
                  if (seed < 0 || seed > 0xffffffffll) throw InvalidParameter("seed", seed, "0..4294967295");
                  p.ga.seed = static_cast<std::uint64_t>(seed);
                  p.background.threshold = background_threshold;
                  p.background.enabled = background_removal;
                  if (labels_arg.is_none()) throw py::value_error("labels is required: a label volume or PNG masks of the slices");
                  validate(p);
                  const auto volume = volume_argument(volume_arg, "volume");
                  const auto labels = rule_labels(labels_arg, slices, axis, target_label, *volume);
                  auto o = std::make_shared<LearnOutput>();
                  o->labels = labels->slices;
                  run_released(progress, [&](const Progress& pr) {
                      o->result = learn_rules(context(), *volume, labels->slices, p, pr);
                      o->pictures = learn_pictures(*volume, labels->slices, o->result);
                      return 0;
                  });
                  o->rules = std::make_shared<RuleTemplate>(o->result.rules);
                  // As the CLI's template names where it was learned.
                  if (!volume->source.empty()) o->rules->provenance["source"] = std::filesystem::absolute(volume->source).lexically_normal().string();
                  o->rules->provenance["labels"] = labels->name;
                  return o;
              },
              py::arg("volume"), py::arg("labels"), py::kw_only(), py::arg("slices") = py::none(), py::arg("axis") = "z", py::arg("target_label") = py::none(),
              py::arg("attributes") = py::none(), py::arg("window") = py::make_tuple(FrequencyParams{}.window, FrequencyParams{}.depth),
              py::arg("value_bins") = FrequencyParams{}.value_bins, py::arg("frequency_bins") = FrequencyParams{}.frequency_bins,
              py::arg("std_window") = AttributeParams{}.std_window, py::arg("size_steps") = AttributeParams{}.size_steps,
              py::arg("size_tolerance") = AttributeParams{}.size_tolerance, py::arg("population") = GaParams{}.population,
              py::arg("crossover") = GaParams{}.crossover, py::arg("mutation") = GaParams{}.mutation, py::arg("stall") = GaParams{}.stall,
              py::arg("generations") = GaParams{}.max_generations, py::arg("initial_density") = GaParams{}.initial_density,
              py::arg("background_threshold") = py::none(), py::arg("background_removal") = BackgroundParams{}.enabled, py::arg("seed") = 0,
              py::arg("progress") = py::none(), kLearnDoc);
}

}  // namespace vistf::python
