// What the rules tab's requests do: learn rules from the painted slices (or load a template)
// and apply them on a worker thread, then show what they find as the 3-D view's enhancement.
#include "ui/viewer/viewer_app.hpp"

namespace vistf::viewer {

void App::start_rules(const std::optional<std::string>& template_path) {
    RulesView& rv = state_.rules;
    showing_errors([&] {
        if (!scene_->has_volume()) throw UsageError("rules: open a volume first");
        if (jobs_.rules) return;
        const gpu::Context* ctx = ctx_.get();
        JobOwner owner;
        owner.volume = scene_->volume_generation();
        RulesJob::Work work;
        if (template_path) {
            RuleTemplate loaded = load_rule_template(*template_path);
            std::optional<SliceLabels> labels;
            if (!rv.slices.empty()) labels = painted_labels(rv);  // the thesis's threshold reads them
            work = [ctx, volume = scene_->shared_volume(), labels, loaded = std::move(loaded)](const Progress& progress, JobLog&) {
                RulesOutcome out;
                out.applied = apply_rules(*ctx, *volume, loaded, labels ? &*labels : nullptr, nullptr, RuleApplyParams{}, progress);
                out.loaded = loaded;
                return out;
            };
            set_status("rules: applying " + *template_path, false);
        } else {
            const SliceLabels labels = painted_labels(rv);
            RuleLearnParams p;
            p.ga.seed = static_cast<std::uint64_t>(rv.seed);
            validate(p);
            work = [ctx, volume = scene_->shared_volume(), labels, p](const Progress& progress, JobLog&) {
                RuleApplyParams apply;
                apply.baseline = false;  // nothing here shows it: what learning applied is the answer
                LearnApplyResult r = learn_and_apply_rules(*ctx, *volume, labels, p, apply, progress);
                return RulesOutcome{std::move(r.learned), std::nullopt, std::move(r.applied)};
            };
            set_status("rules: learning from " + std::to_string(labels.slices.size()) + " slices", false);
        }
        jobs_.rules = std::make_unique<RulesJob>("rules", owner, std::move(work));
    });
}

void App::collect_rules() {
    if (!jobs_.rules || !jobs_.rules->finished()) return;
    const std::unique_ptr<RulesJob> job = std::move(jobs_.rules);
    std::optional<std::string> stale;
    std::optional<RulesOutcome> out = job->take_result_for(current_owner(), stale);
    if (!out) {
        const std::string error = job->error();
        set_status("rules: " + (stale ? "dropped (" + *stale + ")" : error), !stale && error != "cancelled");
        return;
    }
    RulesView& rv = state_.rules;
    if (out->learned) {
        rv.rules = out->learned->rules;
        rv.rules->provenance["source"] = scene_->path();
        rv.fitness_curve = out->learned->ga.fitness_curve;
        rv.learning_dice = out->learned->learning_dice;
    } else {
        rv.rules = out->loaded;
        rv.fitness_curve.clear();
    }
    set_found(rv, std::move(out->applied.refinement.refined));
    rv.warnings = out->applied.warnings;
    rv.active = true;
    apply_rules_view();
    char msg[200];
    const bool poor_fit = out->applied.fit && out->applied.fit->poor;  // other warnings (an old template) are not a poor fit
    std::snprintf(msg, sizeof msg, "rules: %zu rules (fitness %.3f) find %zu voxels; k %.2f%s", rv.rules->rules.size(), rv.rules->fitness, rv.found_voxels, rv.k,
                  poor_fit ? "; the template fits this volume poorly (see the rules tab)" : rv.warnings.empty() ? "" : "; see the rules tab's warnings");
    set_status(msg, false);
}

void App::apply_rules_view() {
    const RulesView& rv = state_.rules;
    if (rv.active && !rv.found.empty() && rv.found.size() == scene_->volume().voxel_count()) scene_->set_opacity_multiplier(enhancement(rv));
    else if (scene_->has_opacity_multiplier()) scene_->set_opacity_multiplier(std::nullopt);
    view_dirty_ = true;
}

}  // namespace vistf::viewer
