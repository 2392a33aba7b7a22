#include "compute/cluster/cluster_visibility.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "compute/cluster/importance_file.hpp"
#include "engine/util/errors.hpp"

namespace vistf {

namespace {

// Weights given in a call name the keyword; weights from a file are that file's problem.
[[noreturn]] void weights_problem(const ClusterVisibilityParams& p, const std::string& what) {
    if (p.weights_source == "importance") throw UsageError("importance: " + what);
    throw InputError(p.weights_source + ": " + what);
}

}  // namespace

void validate(const ClusterVisibilityParams& p) {
    if (p.importance != "uniform" && p.importance != "size" && p.importance != "weights")
        throw InvalidParameter("importance", "\"" + p.importance + "\"", "uniform, size or a file of weights");
    if (!(p.size_floor >= 0 && p.size_floor < 1)) throw InvalidParameter("size-floor", p.size_floor, "[0, 1)");
    if (p.importance == "weights" && p.weights.empty()) weights_problem(p, "no weights: give one weight >= 0 per cluster");
    for (const double w : p.weights)
        if (!(w >= 0 && std::isfinite(w))) weights_problem(p, "weight " + std::to_string(w) + " is not a finite number >= 0");
    if (p.newton.iterations < 0 || p.newton.iterations > 1000) throw InvalidParameter("iterations", p.newton.iterations, "0..1000");
    validate(p.visibility);
}

std::vector<double> cluster_target(const std::vector<std::size_t>& cluster_voxels, const ClusterVisibilityParams& p) {
    validate(p);
    const std::size_t k = cluster_voxels.size();
    if (p.importance == "weights" && p.weights.size() != k)
        weights_problem(p, std::to_string(p.weights.size()) + " weights for " + std::to_string(k) + " clusters: give one weight per cluster, in id order");
    const double total = static_cast<double>(std::accumulate(cluster_voxels.begin(), cluster_voxels.end(), std::size_t{0}));
    std::vector<double> q(k + 1, 0.0);
    for (std::size_t i = 0; i < k; ++i) {
        const double n = static_cast<double>(cluster_voxels[i]);
        if (n == 0 || n < p.size_floor * total) continue;  // too small to be a structure: no share
        q[i + 1] = p.importance == "size" ? n : p.importance == "weights" ? p.weights[i] : 1.0;
    }
    const double sum = std::accumulate(q.begin(), q.end(), 0.0);
    if (!(sum > 0)) throw InvalidParameter("importance", "no cluster", "at least one cluster above the size floor with a weight > 0");
    for (double& v : q) v /= sum;
    return q;
}

void set_importance(ClusterVisibilityParams& p, const std::string& value) {
    if (value == "uniform" || value == "size") {
        p.importance = value;
        p.weights.clear();
        return;
    }
    p.importance = "weights";
    p.weights = load_importance_weights(value);
    p.weights_source = value;
}

std::vector<double> cluster_shares(const VisibilityBins& vis) {
    std::vector<double> share(vis.vis.size() > 0 ? vis.vis.size() - 1 : 0, 0.0);
    double total = 0;
    for (std::size_t b = 1; b < vis.vis.size(); ++b) total += vis.vis[b];
    if (total > 0)
        for (std::size_t b = 1; b < vis.vis.size(); ++b) share[b - 1] = vis.vis[b] / total;
    return share;
}

ClusterVisibilityResult balance_cluster_visibility(const DeviceVolume& volume, const std::vector<std::uint16_t>& ids,
                                                   const std::vector<std::size_t>& cluster_voxels, const std::vector<float>& initial,
                                                   const ClusterVisibilityParams& params, const Progress& progress) {
    const std::size_t k = cluster_voxels.size();
    if (initial.size() != k) throw std::invalid_argument("balance_cluster_visibility: one initial opacity per cluster");
    if (k + 1 > 65535) throw InvalidParameter("clusters", k, "1..65534");
    const std::vector<double> q = cluster_target(cluster_voxels, params);
    VisibilityParams vp = params.visibility;
    vp.intensity_bins = static_cast<std::uint32_t>(k + 1);  // bin 0: the background, never seen
    vp.gradient_bins = 1;
    GpuVisibility visibility(volume, vp, LabelBins{&ids, params.smooth_labels});

    std::vector<float> start(k + 1, 0.0f);
    std::copy(initial.begin(), initial.end(), start.begin() + 1);
    const int evaluations = params.newton.iterations + 2;  // the opacities as given, then Newton's (at most)
    int done = 0;
    auto observe = [&](const std::vector<float>& corrected) {
        progress.throw_if_cancelled("cluster visibility");
        VisibilityBins vis = visibility.compute(corrected);
        progress.report("cluster visibility", static_cast<double>(++done) / evaluations);
        return vis;
    };
    progress.report("cluster visibility", 0);
    ClusterVisibilityResult r;
    r.target.assign(q.begin() + 1, q.end());
    // The opacities as given first: Newton's own first evaluation already hides the clusters
    // without a share, so "before" would differ between the styles.
    const VisibilityBins given = observe(corrected_opacity(start, vp.step));
    r.share_before = cluster_shares(given);
    r.js_divergence = {js_divergence(given.distribution(), q)};
    if (params.newton.iterations == 0) {
        r.opacity = initial;
        r.share_after = r.share_before;
    } else {
        NewtonResult newton = optimize_opacity(observe, start, q, vp.step, params.newton);
        r.opacity.assign(newton.opacity.begin() + 1, newton.opacity.end());
        r.share_after = cluster_shares(newton.final_visibility);
        r.js_divergence.insert(r.js_divergence.end(), newton.js_divergence.begin(), newton.js_divergence.end());
    }
    progress.report("cluster visibility", 1);  // Newton's tolerance may have stopped it early
    return r;
}

}  // namespace vistf
