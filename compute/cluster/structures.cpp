#include "compute/cluster/structures.hpp"

#include <algorithm>
#include <sstream>

#include "compute/preprocess/background.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"

namespace vistf {

namespace {

void check_ids(const std::vector<int>& ids, int k, const char* option) {
    for (const int c : ids)
        if (c < 0 || c >= k) throw InvalidParameter(option, c + 1, "cluster ids 1.." + std::to_string(k));
}

bool in_unit_range(double v) { return v >= 0 && v <= 1; }

OptionError colour_error(const std::string& text) { return OptionError("{color} must be R,G,B in [0, 1], got \"" + literal_in_option_words(text) + "\""); }

void check_weight(const WeightEdit& e) {
    if (!(e.weight > 0 && e.weight <= 1e6)) throw InvalidParameter("weight", e.weight, "(0, 1e6]");
    if (e.with.empty()) throw InvalidParameter("with", "nothing", "one or more cluster ids");
    // A cluster cannot compete with itself: the edit would move nothing yet save the weight.
    if (std::find(e.with.begin(), e.with.end(), e.cluster) != e.with.end())
        throw InvalidParameter("with", e.cluster + 1, "clusters other than the weighted one (" + std::to_string(e.cluster + 1) + ")");
}

// Algorithm 1 on the voxels of {cluster} u with: their features again, normalised as in the
// session, reassigned, written back into the id volume.
void edit_weight(const gpu::Context& ctx, const Volume& volume, ClusterSession& s, const WeightEdit& e, StructureOutcome& out, const Progress& progress) {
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
    for (std::size_t i = 0; i < k; ++i) {
        out.voxels_before[i] = s.clusters[i].voxels;
        if (involved[i]) out.edited_clusters.push_back(static_cast<int>(i));
    }
    for (std::size_t r = 0; r < voxels.size(); ++r) {
        if (labels[r] == before[r]) continue;
        ++out.voxels_lost[before[r]];
        ++out.voxels_gained[labels[r]];
        out.moved.push_back(voxels[r]);
        s.ids[voxels[r]] = static_cast<std::uint16_t>(labels[r] + 1);
    }
    s.clusters = summarize_clusters(ctx, volume, values, session_voxels(s), s.ids, s.centres.k);
    for (const auto& c : s.clusters) out.voxels_after.push_back(c.voxels);
}

}  // namespace

std::vector<int> cluster_indices(const std::vector<std::int64_t>& ids, const std::string& option) {
    std::vector<int> out;
    for (const std::int64_t id : ids) {
        if (id < 1 || id > kMaxClusters) throw InvalidParameter(option, id, "cluster ids 1.." + std::to_string(kMaxClusters));
        out.push_back(static_cast<int>(id) - 1);
    }
    return out;
}

std::vector<std::int64_t> parse_cluster_ids(const std::string& text, const std::string& option) {
    std::vector<std::int64_t> out;
    for (const auto& part : text::split(text, ",")) {
        const auto v = text::parse_int(part);
        if (!v) throw OptionError("{" + option + "} takes cluster ids separated by commas, got \"" + literal_in_option_words(text) + "\"");
        out.push_back(*v);
    }
    return out;
}

std::array<float, 3> parse_structure_colour(const std::string& text) {
    const auto parts = text::split(text, ",");
    if (parts.size() != 3) throw colour_error(text);
    std::array<float, 3> rgb{};
    for (int c = 0; c < 3; ++c) {
        const auto v = text::parse_double(parts[c]);
        if (!v || !in_unit_range(*v)) throw colour_error(text);
        rgb[c] = static_cast<float>(*v);
    }
    return rgb;
}

std::pair<std::int64_t, double> parse_weight_option(const std::string& text) {
    const auto eq = text.find('=');
    const auto c = eq == std::string::npos ? std::nullopt : text::parse_int(std::string_view(text).substr(0, eq));
    const auto v = eq == std::string::npos ? std::nullopt : text::parse_double(std::string_view(text).substr(eq + 1));
    if (!c || !v) throw OptionError("{weight} takes C=VALUE, a cluster id and a weight, got \"" + literal_in_option_words(text) + "\"");
    return {*c, *v};
}

std::optional<WeightEdit> weight_edit(const std::optional<std::pair<std::int64_t, double>>& weight, const std::optional<std::vector<std::int64_t>>& with) {
    if (!weight) {
        // Python's keyword is with_, the CLI's --with: the words name the weight only.
        if (with) throw OptionError("{with|with_} was given without {weight}: it applies to a weight edit only");
        return std::nullopt;
    }
    WeightEdit e{cluster_indices({weight->first}, "weight").front(), static_cast<float>(weight->second), with ? cluster_indices(*with, "with") : std::vector<int>{}};
    if (!(weight->second > 0 && weight->second <= 1e6)) throw InvalidParameter("weight", weight->second, "(0, 1e6]");  // before the float rounds it
    check_weight(e);
    return e;
}

void validate(const StructureRequest& r) {
    if (r.rgb && !std::ranges::all_of(*r.rgb, [](float c) { return in_unit_range(c); })) {
        std::ostringstream text;
        text << (*r.rgb)[0] << ',' << (*r.rgb)[1] << ',' << (*r.rgb)[2];
        throw colour_error(text.str());
    }
    if (r.opacity && !in_unit_range(*r.opacity)) throw InvalidParameter("opacity", *r.opacity, "[0, 1]");
    if (r.weight) check_weight(*r.weight);
}

const std::string& session_volume_path(const ClusterSession& s, const std::string& session_name) {
    if (s.input.empty())
        throw InputError(session_name + " was made from a volume in memory (vistf.cluster on an array) and names no volume file to render");
    return s.input;
}

StructureOutcome apply_structures(const gpu::Context& ctx, const Volume& volume, ClusterSession& s, const StructureRequest& r, const Progress& progress) {
    validate(r);
    if (volume.dims != s.dims) {
        // The session's own volume when it is another file than the one given.
        const std::string made_from = s.input.empty() || s.input == volume.source ? "" : " (" + s.input + ")";
        throw InputError((volume.source.empty() ? std::string("the volume") : volume.source) + ": its grid differs from the one the session was made on" + made_from);
    }
    const int k = s.centres.k;
    check_ids(r.show, k, "show");
    if (r.weight) {
        check_ids({r.weight->cluster}, k, "weight");
        check_ids(r.weight->with, k, "with");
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
    for (int c = 0; c < k; ++c)
        if (out.styles[c].opacity > 0) out.shown_clusters.push_back(c);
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
