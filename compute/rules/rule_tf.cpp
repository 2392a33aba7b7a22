#include "compute/rules/rule_tf.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "engine/util/errors.hpp"

namespace vistf {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

RuleVolume rule_volume(const gpu::Context& ctx, const Volume& volume, const BackgroundParams& bg, const AttributeParams& attributes, int value_bins,
                       const Progress& progress, double* attribute_seconds) {
    RuleVolume r;
    r.values = voxel_values(volume);
    progress.report("background", 0);
    r.background = remove_background(volume, r.values, bg);
    progress.throw_if_cancelled("rule attributes");
    const auto t = Clock::now();
    std::vector<std::uint8_t> size_where(volume.voxel_count());
    for (std::size_t i = 0; i < size_where.size(); ++i) size_where[i] = !r.background.mask[i];
    const AttributeVolume raw = rule_attributes_gpu(ctx, volume, r.values, attributes, progress, &size_where);
    r.scales = fit_attribute_scales(volume, raw, attributes, r.background.mask);
    r.bins = attribute_bins(raw, r.scales, value_bins);
    if (attribute_seconds) *attribute_seconds = since(t);
    return r;
}

void validate(const RuleApplyParams& params, bool labelled) {
    if (params.refine.max_sel2d < 1 || params.refine.max_sel2d > 1000) throw InvalidParameter("max-sel2d", params.refine.max_sel2d, "1..1000");
    if (params.refine.mode == RefineMode::learned && !labelled) throw OptionError("{refine} learned needs {labels} (and {slices}) to learn from");
}

void validate(const RuleLearnParams& p) {
    validate(p.background);
    validate(p.attributes);
    validate(p.frequency);
    validate(p.ga);
    const std::size_t attributes = p.attributes.attributes.size();
    if (attributes * static_cast<std::size_t>(p.frequency.value_bins) > 64)
        throw InvalidParameter("value-bins", p.frequency.value_bins,
                               "2.." + std::to_string(64 / std::max<std::size_t>(attributes, 1)) + " with " + std::to_string(attributes) +
                                   " attributes (the rules hold at most 64 groups)");
}

namespace {

ApplyResult apply_to(const gpu::Context& ctx, const Volume& volume, const RuleVolume& rv, const RuleTemplate& rules, const SliceLabels* labels,
                     const std::vector<std::uint8_t>* truth, const RuleApplyParams& p, const Progress& progress) {
    const auto start = Clock::now();
    ApplyResult r;
    r.background = rv.background;
    auto t = Clock::now();
    FrequencyParams fp = rules.frequency;
    if (labels) fp.axis = labels->axis;
    const BinnedVolume binned{volume.dims, static_cast<int>(rules.attributes.attributes.size()), &rv.bins};
    std::vector<std::uint8_t> foreground(volume.voxel_count());
    for (std::size_t i = 0; i < foreground.size(); ++i) foreground[i] = !rv.background.mask[i];
    r.counts = rule_counts_gpu(ctx, binned, rule_masks(rules.space(), rules.rules), fp, progress, &foreground);
    r.timings_s.evaluation = since(t);
    progress.throw_if_cancelled("refinement");
    t = Clock::now();
    progress.report("refinement", 0);
    RefineParams rp = p.refine;
    rp.axis = fp.axis;
    if (rp.mode == RefineMode::from_template && !rules.refinement) {
        rp.mode = RefineMode::thesis;
        r.warnings.push_back("the template has no learned refinement (it was written before templates stored one): the thesis's refinement is used; "
                             "learn the rules again to store one");
    }
    if (rp.mode == RefineMode::from_template) {
        rp.threshold = rules.refinement->threshold;
        rp.sel2d = rules.refinement->sel2d;
    } else if (!labels) {
        rp.threshold = rules.mean_target;
    }
    r.refine_mode = rp.mode;
    r.refinement = refine_counts(r.counts, volume.dims, labels, rv.background.mask, rp);
    progress.report("refinement", 1);
    r.timings_s.refinement = since(t);
    r.attribute_histograms = attribute_histograms(rv.bins, rv.background.mask, static_cast<int>(rules.attributes.attributes.size()), rules.frequency.value_bins);
    if (rules.training) {
        r.fit = template_fit(rules, r.attribute_histograms, target_share(r.refinement.refined, rv.background.mask));
        for (auto& w : template_fit_warnings(*r.fit)) r.warnings.push_back(std::move(w));
    }
    if (truth) r.agreement = agreement(r.refinement.refined, *truth);
    if (labels && p.baseline) {
        t = Clock::now();
        r.baseline = interval_baseline(rv.values, volume.dims, *labels, rv.background.mask);
        if (truth) r.baseline_agreement = agreement(r.baseline->target, *truth);
        r.timings_s.baseline = since(t);
    }
    r.timings_s.total = since(start);
    return r;
}

}  // namespace

LearnResult learn_rules(const gpu::Context& ctx, const Volume& volume, const SliceLabels& labels, const RuleLearnParams& p_in, const Progress& progress) {
    const auto start = Clock::now();
    RuleLearnParams p = p_in;
    p.frequency.axis = labels.axis;
    validate(p);
    if (labels.target.size() != volume.voxel_count()) throw std::invalid_argument("learn_rules: labels do not match the volume");
    LearnResult r;
    auto t = Clock::now();
    double attribute_seconds = 0;
    // The whole volume's attributes, not only the labelled slices' windows: the learned
    // refinement below needs them all, and the samples' attributes are the same either way.
    const RuleVolume rv = rule_volume(ctx, volume, p.background, p.attributes, p.frequency.value_bins, progress, &attribute_seconds);
    r.timings_s.attributes = attribute_seconds;
    r.timings_s.background = since(t) - attribute_seconds;
    r.background = rv.background;

    // Samples: the labelled slices' voxels, background left out (a target voxel never is).
    std::vector<std::uint32_t> samples;
    std::vector<std::uint8_t> target;
    for (const auto i : slice_voxels(volume.dims, labels.axis, labels.slices))
        if (labels.target[i] || !rv.background.mask[i]) {
            samples.push_back(i);
            target.push_back(labels.target[i]);
        }
    t = Clock::now();
    const BinnedVolume binned{volume.dims, static_cast<int>(p.attributes.attributes.size()), &rv.bins};
    const Signatures signatures = local_signatures_gpu(ctx, binned, samples, p.frequency, progress);
    r.timings_s.distributions = since(t);

    t = Clock::now();
    const RuleSpace space{p.attributes.attributes, p.frequency.value_bins, p.frequency.frequency_bins};
    const RuleFitness fitness(space, signatures, target);
    r.target_samples = fitness.targets();
    r.other_samples = fitness.others();
    r.candidates = fitness.candidates().size();
    r.ga = run_ga(fitness, p.ga, progress);
    r.timings_s.ga = since(t);
    r.confusion = fitness.confusion(r.ga.best);
    const double tp = static_cast<double>(r.confusion.tp);
    r.learning_dice = 2 * tp / (2 * tp + static_cast<double>(r.confusion.fp + r.confusion.fn));

    RuleTemplate& tm = r.rules;
    tm.attributes = p.attributes;
    tm.frequency = p.frequency;
    tm.rules = fitness.rules(r.ga.best);
    tm.fitness = r.ga.best_fitness;
    tm.background_removal = p.background.enabled;
    tm.background_threshold = p.background.threshold;
    // The thesis's threshold: round(mean n_s over the target samples).
    double sum = 0;
    for (std::size_t s = 0; s < samples.size(); ++s)
        if (target[s]) sum += satisfied_rules(space, signatures.row(s), tm.rules);
    tm.mean_target = static_cast<int>(std::lround(sum / static_cast<double>(r.target_samples)));
    tm.provenance = {{"source", volume.source},
                     {"slices", labels.slices},
                     {"seed", p.ga.seed},
                     {"candidates", r.candidates},
                     {"generations", r.ga.generations},
                     {"target_samples", r.target_samples},
                     {"other_samples", r.other_samples}};
    if (tm.rules.empty()) throw InputError("the GA selected no rule (fitness " + std::to_string(r.ga.best_fitness) + "); label more of the target");

    // The labels are here: learn the refinement now, so that the template carries it (and
    // what this volume looked like) to every volume it is applied to.
    t = Clock::now();
    RuleApplyParams learned;
    learned.refine.mode = RefineMode::learned;
    learned.baseline = false;
    r.applied = apply_to(ctx, volume, rv, tm, &labels, nullptr, learned, progress);
    tm.refinement = LearnedRefinement{r.applied.refinement.threshold, r.applied.refinement.sel2d, r.applied.refinement.labelled_dice};
    tm.training = TrainingProfile{r.applied.attribute_histograms, target_share(r.applied.refinement.refined, r.applied.background.mask)};
    r.timings_s.refinement = since(t);
    r.timings_s.total = since(start);
    return r;
}

ApplyResult apply_rules(const gpu::Context& ctx, const Volume& volume, const RuleTemplate& rules, const SliceLabels* labels,
                        const std::vector<std::uint8_t>* truth, const RuleApplyParams& p, const Progress& progress) {
    const auto start = Clock::now();
    if (labels && labels->target.size() != volume.voxel_count()) throw std::invalid_argument("apply_rules: labels do not match the volume");
    if (truth && truth->size() != volume.voxel_count()) throw std::invalid_argument("apply_rules: truth does not match the volume");
    BackgroundParams bg;
    bg.enabled = rules.background_removal;
    bg.threshold = rules.background_threshold;
    double attribute_seconds = 0;
    const RuleVolume rv = rule_volume(ctx, volume, bg, rules.attributes, rules.frequency.value_bins, progress, &attribute_seconds);
    ApplyResult r = apply_to(ctx, volume, rv, rules, labels, truth, p, progress);
    r.timings_s.attributes = attribute_seconds;
    r.timings_s.total = since(start);
    return r;
}

LearnApplyResult learn_and_apply_rules(const gpu::Context& ctx, const Volume& volume, const SliceLabels& labels, const RuleLearnParams& learn,
                                       const RuleApplyParams& apply, const Progress& progress) {
    LearnApplyResult r{learn_rules(ctx, volume, labels, learn, progress), {}};
    if (apply.refine.mode == RefineMode::from_template && !apply.baseline) {
        r.applied = r.learned.applied;
        // The learned refinement on these labels is the template's; measured against the
        // profile it now holds, the fit is exact.
        r.applied.refine_mode = RefineMode::from_template;
        r.applied.fit = template_fit(r.learned.rules, r.applied.attribute_histograms, r.learned.rules.training->target_share);
    } else {
        r.applied = apply_rules(ctx, volume, r.learned.rules, &labels, nullptr, apply, progress);
    }
    return r;
}

std::vector<float> enhancement_multiplier(const std::vector<std::uint8_t>& counts, double k, double context) {
    std::vector<float> m(counts.size());
    for (std::size_t i = 0; i < counts.size(); ++i) m[i] = static_cast<float>(counts[i] ? 1.0 + k * std::log(counts[i] + 1.0) : context);
    return m;
}

}  // namespace vistf
