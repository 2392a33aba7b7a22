#include "compute/cluster/structures.hpp"

#include <algorithm>

#include "compute/preprocess/background.hpp"
#include "engine/util/errors.hpp"

namespace vistf {

namespace {

void check_ids(const std::vector<int>& ids, int k, const char* option) {
    for (const int c : ids)
        if (c < 0 || c >= k) throw InvalidParameter(option, c + 1, "cluster ids 1.." + std::to_string(k));
}

// Algorithm 1 on the voxels of {cluster} u with: their features again, normalised as in the
// session, reassigned, written back into the id volume.
void edit_weight(const gpu::Context& ctx, const Volume& volume, ClusterSession& s, const WeightEdit& e, StructureOutcome& out, const Progress& progress) {
    if (volume.dims != s.dims) throw InputError(volume.source + ": its grid differs from the session's (" + s.input + ")");
    std::vector<char> involved(static_cast<std::size_t>(s.centres.k), 0);
    involved[e.cluster] = 1;
    for (const int c : e.with) involved[c] = 1;
    std::vector<std::uint32_t> voxels;
    for (std::size_t i = 0; i < s.ids.size(); ++i)
        if (s.ids[i] > 0 && involved[s.ids[i] - 1]) voxels.push_back(static_cast<std::uint32_t>(i));
    const std::vector<float> values = voxel_values(volume);
    FeatureTable features = voxel_features_gpu(ctx, feature_input(volume, values, voxels), s.features, progress);
    normalize(features, s.normalization);
    std::vector<std::uint32_t> labels(voxels.size());
    for (std::size_t r = 0; r < voxels.size(); ++r) labels[r] = s.ids[voxels[r]] - 1u;
    const std::vector<std::uint32_t> before = labels;
    out.moved_voxels = edit_cluster_weight(features, labels, s.centres, e.cluster, e.weight, e.with);
    const auto k = static_cast<std::size_t>(s.centres.k);
    out.voxels_before.assign(k, 0);
    out.voxels_lost.assign(k, 0);
    out.voxels_gained.assign(k, 0);
    for (std::size_t i = 0; i < k; ++i) out.voxels_before[i] = s.clusters[i].voxels;
    for (std::size_t r = 0; r < voxels.size(); ++r) {
        if (labels[r] == before[r]) continue;
        ++out.voxels_lost[before[r]];
        ++out.voxels_gained[labels[r]];
        out.moved.push_back(voxels[r]);
        s.ids[voxels[r]] = static_cast<std::uint16_t>(labels[r] + 1);
    }
    s.clusters = summarize_clusters(ctx, volume, values, session_voxels(s), s.ids, s.centres.k);
}

}  // namespace

StructureOutcome apply_structures(const gpu::Context& ctx, const Volume& volume, ClusterSession& s, const StructureRequest& r, const Progress& progress) {
    const int k = s.centres.k;
    check_ids(r.show, k, "show");
    if (r.weight) {
        check_ids({r.weight->cluster}, k, "weight");
        check_ids(r.weight->with, k, "with");
        if (r.weight->with.empty()) throw InvalidParameter("with", "nothing", "one or more cluster ids");
        // A cluster cannot compete with itself: the edit would move nothing yet save the weight.
        if (std::find(r.weight->with.begin(), r.weight->with.end(), r.weight->cluster) != r.weight->with.end())
            throw InvalidParameter("with", r.weight->cluster + 1, "clusters other than the weighted one (" + std::to_string(r.weight->cluster + 1) + ")");
    }
    std::vector<const Structure*> fused;
    for (const auto& name : r.fuse) {
        const auto it = std::find_if(s.structures.begin(), s.structures.end(), [&](const Structure& x) { return x.name == name; });
        if (it == s.structures.end()) {
            std::string known;
            for (const auto& x : s.structures) known += (known.empty() ? "" : ", ") + x.name;
            throw InvalidParameter("fuse", "\"" + name + "\"", known.empty() ? "saved structures (none saved yet)" : "saved structures: " + known);
        }
        fused.push_back(&*it);
    }
    if (r.save_as && (r.save_as->empty() || r.show.empty()))
        throw InvalidParameter("save-structure", "\"" + *r.save_as + "\"", "a non-empty name, with --show naming its clusters");

    StructureOutcome out;
    if (r.weight) {
        edit_weight(ctx, volume, s, *r.weight, out, progress);
        out.session_changed = true;
        out.highlight_moved = r.highlight_edit;
    }
    out.styles.assign(static_cast<std::size_t>(k), ClusterStyle{});
    if (r.show.empty() && fused.empty() && r.weight && r.highlight_edit) {
        out.styles[r.weight->cluster] = s.overview[r.weight->cluster];
        for (const int c : r.weight->with) out.styles[c] = s.overview[c];
    } else if (r.show.empty() && fused.empty()) {
        out.styles = s.overview;
    } else {
        for (const Structure* st : fused)
            for (const int c : st->clusters) out.styles[c] = {st->rgb, st->opacity};
        for (const int c : r.show) out.styles[c] = {r.rgb.value_or(s.overview[c].rgb), r.opacity.value_or(s.overview[c].opacity)};
    }
    if (r.save_as) {
        Structure st{*r.save_as, r.show, r.rgb.value_or(s.overview[r.show.front()].rgb), r.opacity.value_or(s.overview[r.show.front()].opacity)};
        const auto it = std::find_if(s.structures.begin(), s.structures.end(), [&](const Structure& x) { return x.name == st.name; });
        if (it != s.structures.end()) *it = st;  // saving a name again replaces it
        else s.structures.push_back(st);
        out.session_changed = true;
    }
    return out;
}

LabelHook structure_label_hook(const ClusterSession& s, const StructureOutcome& o, double step) {
    if (!o.highlight_moved || o.moved.empty()) return cluster_label_hook(s.ids, o.styles, step);
    // The moved voxels as label K + 1, in their own style after the clusters'.
    std::vector<std::uint16_t> ids = s.ids;
    const auto moved_label = static_cast<std::uint16_t>(o.styles.size() + 1);
    for (const std::uint32_t v : o.moved) ids[v] = moved_label;
    std::vector<ClusterStyle> styles = o.styles;
    styles.push_back({kMovedVoxelColour, kMovedVoxelOpacity});
    return cluster_label_hook(std::move(ids), styles, step);
}

}  // namespace vistf
