#pragma once
// The viewer's jobs (jobs.hpp), at most one of each kind, and what each leaves behind. Each
// reads a snapshot: the scene's shared volume or preparation, and copies of the rest. The
// clustering run's types are in cluster_run.hpp.
#include <array>
#include <memory>
#include <optional>
#include <string>

#include "compute/cluster/structures.hpp"
#include "compute/rules/rule_tf.hpp"
#include "ui/viewer/attention_view.hpp"
#include "ui/viewer/auto_tf_job.hpp"
#include "ui/viewer/cluster_run.hpp"
#include "ui/viewer/tf_export_job.hpp"

namespace vistf::viewer {

/// The rules learned (or the template loaded) and what they find.
struct RulesOutcome {
    std::optional<LearnResult> learned;
    std::optional<RuleTemplate> loaded;
    ApplyResult applied;
};
using RulesJob = Job<RulesOutcome>;

/// A weight edit or a structure saved, on a copy of the session; the request says what was
/// asked ("cluster 3 at weight 2.0: moved "), for the status line.
struct ClusterEditOutcome {
    ClusterSession session;
    StructureOutcome outcome;
};
using ClusterEditJob = Job<ClusterEditOutcome, std::string>;

using AttentionJob = Job<AttentionAnalysis>;

struct Jobs {
    std::unique_ptr<AutoTfJob> auto_tf;
    std::unique_ptr<RulesJob> rules;
    std::unique_ptr<ClusterEditJob> cluster_edit;
    std::unique_ptr<TfExportJob> tf_export;
    std::unique_ptr<AttentionJob> attention;
    std::unique_ptr<ClusterRunJob> cluster_run;  ///< the clusters tab's clustering of the open volume

    static constexpr std::size_t kKinds = 6;
    /// Each job there is (null where none), in this order.
    std::array<AnyJob*, kKinds> all() const {
        return {auto_tf.get(), rules.get(), cluster_edit.get(), tf_export.get(), attention.get(), cluster_run.get()};
    }
    bool any() const {
        for (const AnyJob* j : all())
            if (j) return true;
        return false;
    }
    /// Cancels, waits for and destroys every job: none of their results is taken.
    void stop_all() {
        auto_tf.reset();
        rules.reset();
        cluster_edit.reset();
        tf_export.reset();
        attention.reset();
        cluster_run.reset();
    }
};

}  // namespace vistf::viewer
