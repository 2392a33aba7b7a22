#include "compute/cluster/two_level.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include "engine/render/device_volume.hpp"
#include "engine/util/errors.hpp"

namespace vistf {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Renumbers labels 0..n-1 keeping their order (the smallest becomes 0).
// Returns how many distinct labels there are.
int compact_labels(std::vector<int>& labels) {
    std::vector<int> present(labels);
    std::sort(present.begin(), present.end());
    present.erase(std::unique(present.begin(), present.end()), present.end());
    for (int& l : labels) l = static_cast<int>(std::lower_bound(present.begin(), present.end(), l) - present.begin());
    return static_cast<int>(present.size());
}

// The overview's visibility per cluster as the label hook shows it; with the visibility style
// the opacities are moved by Newton until each cluster gets its share, and written back.
ClusterVisibilityResult balance_overview(const gpu::Context& ctx, const Volume& volume, ClusterResult& r, const OverviewParams& p, const Progress& progress) {
    std::vector<std::size_t> voxels;
    std::vector<float> opacity;
    for (std::size_t i = 0; i < r.clusters.size(); ++i) {
        voxels.push_back(r.clusters[i].voxels);
        opacity.push_back(r.overview[i].opacity);
    }
    ClusterVisibilityParams balance = p.balance;
    if (p.style == OverviewParams::Style::eq411) balance.newton.iterations = 0;  // the shares of eq. 4.11's opacities only
    const VolumeRenderData vol = prepare_volume(volume);
    const DeviceVolume device(ctx, vol);
    ClusterVisibilityResult shown = balance_cluster_visibility(device, r.ids, voxels, opacity, balance, progress);
    for (std::size_t i = 0; i < r.overview.size(); ++i) r.overview[i].opacity = shown.opacity[i];
    return shown;
}

}  // namespace

void validate(const ClusterParams& p) {
    validate(p.background);
    validate(p.features);
    validate(p.som);
    if (p.normalization != "zscore" && p.normalization != "minmax") throw InvalidParameter("normalization", "\"" + p.normalization + "\"", "zscore or minmax");
    if (!(p.sample_fraction > 0 && p.sample_fraction <= 1)) throw InvalidParameter("sample", p.sample_fraction, "(0, 1]");
    if (p.clusters < 1 || p.clusters > kMaxClusters) throw InvalidParameter("clusters", p.clusters, "1.." + std::to_string(kMaxClusters));
    validate(p.overview);
    if (p.centre_refinement < 0 || p.centre_refinement > 10000) throw InvalidParameter("refine-centres", p.centre_refinement, "0..10000");
    if (p.clusters > p.som.size * p.som.size) throw InvalidParameter("clusters", p.clusters, "1..the SOM's neurons (" + std::to_string(p.som.size * p.som.size) + ")");
}

ClusterParams::SecondLevel parse_second_level(const std::string& name) {
    using Level = ClusterParams::SecondLevel;
    for (const Level l : {Level::umatrix, Level::umatrix_hits})
        if (name == second_level_name(l)) return l;
    throw OptionError("{second-level} must be umatrix or umatrix-hits, got \"" + literal_in_option_words(name) + "\"");
}

const char* second_level_name(ClusterParams::SecondLevel level) { return level == ClusterParams::SecondLevel::umatrix ? "umatrix" : "umatrix-hits"; }

std::size_t sample_size(std::size_t rows, double fraction, std::size_t floor) {
    const auto wanted = static_cast<std::size_t>(std::llround(fraction * static_cast<double>(rows)));
    return std::min(rows, std::max(wanted, std::min(floor, rows)));
}

std::vector<std::size_t> sample_rows(std::size_t rows, std::size_t count, std::uint32_t seed) {
    std::vector<std::size_t> all(rows);
    for (std::size_t i = 0; i < rows; ++i) all[i] = i;
    std::mt19937_64 rng(seed);
    // A partial Fisher-Yates shuffle: the first `count` places are a uniform sample.
    for (std::size_t i = 0; i < count && i + 1 < rows; ++i) std::swap(all[i], all[i + rng() % (rows - i)]);
    all.resize(count);
    std::sort(all.begin(), all.end());
    return all;
}

std::vector<std::uint16_t> cluster_ids(std::size_t voxel_count, const std::vector<std::uint32_t>& voxels, const std::vector<std::uint32_t>& assignment) {
    std::vector<std::uint16_t> ids(voxel_count, 0);
    for (std::size_t r = 0; r < voxels.size(); ++r) ids[voxels[r]] = static_cast<std::uint16_t>(assignment[r] + 1);
    return ids;
}

std::vector<ClusterSummary> summarize_clusters(const gpu::Context& ctx, const Volume& volume, const std::vector<float>& values,
                                               const std::vector<std::uint32_t>& voxels, const std::vector<std::uint16_t>& ids, int k) {
    FeatureParams basic;
    basic.features = {VoxelFeature::intensity, VoxelFeature::gradient};
    const FeatureTable raw = voxel_features_gpu(ctx, feature_input(volume, values, voxels), basic);
    std::vector<ClusterSummary> s(static_cast<std::size_t>(k));
    std::vector<double> sum_i(k, 0.0), sum_g(k, 0.0);
    for (std::size_t r = 0; r < voxels.size(); ++r) {
        const int id = ids[voxels[r]];
        if (id == 0 || id > k) continue;
        s[id - 1].voxels += 1;
        sum_i[id - 1] += raw.row(r)[0];
        sum_g[id - 1] += raw.row(r)[1];
    }
    for (int i = 0; i < k; ++i)
        if (s[i].voxels) {
            s[i].mean_intensity = sum_i[i] / static_cast<double>(s[i].voxels);
            s[i].mean_gradient = sum_g[i] / static_cast<double>(s[i].voxels);
        }
    return s;
}

ClusterResult run_clustering(const gpu::Context& ctx, const Volume& volume, const ClusterParams& p, const Progress& progress) {
    validate(p);
    const auto start = Clock::now();
    ClusterResult r;
    auto t = Clock::now();
    progress.report("background", 0);
    const std::vector<float> values = voxel_values(volume);
    r.background = remove_background(volume, values, p.background);
    r.voxels.reserve(r.background.foreground_voxels);
    for (std::size_t i = 0; i < values.size(); ++i)
        if (!r.background.mask[i]) r.voxels.push_back(static_cast<std::uint32_t>(i));
    progress.report("background", 1);
    r.timings_s.region_growing = seconds_since(t);
    progress.throw_if_cancelled("clustering");

    t = Clock::now();
    r.features = voxel_features_gpu(ctx, feature_input(volume, values, r.voxels), p.features, progress);
    r.normalization = fit_normalization(r.features, p.normalization);
    normalize(r.features, r.normalization);
    r.timings_s.features = seconds_since(t);
    progress.throw_if_cancelled("clustering");

    t = Clock::now();
    const int dims = r.features.columns;
    const auto rows = sample_rows(r.features.rows, sample_size(r.features.rows, p.sample_fraction, p.sample_floor), p.seed);
    std::vector<float> sample(rows.size() * dims);
    for (std::size_t j = 0; j < rows.size(); ++j) std::copy_n(r.features.row(rows[j]), dims, sample.data() + j * dims);
    SomParams som = p.som;
    som.seed = p.seed;
    r.training = train_som(&ctx, sample, rows.size(), dims, som, progress);
    r.u_matrix = u_matrix(r.training.som);
    r.timings_s.som = seconds_since(t);
    progress.throw_if_cancelled("clustering");

    t = Clock::now();
    using Level = ClusterParams::SecondLevel;
    NcutInput map{som.size, som.size, r.u_matrix, {}};
    if (p.second_level == Level::umatrix_hits) {
        map.valid.resize(r.training.hits.size());
        for (std::size_t j = 0; j < map.valid.size(); ++j) map.valid[j] = r.training.hits[j] > 0;
    }
    NcutParams cut;
    cut.k = std::min<int>(p.clusters, static_cast<int>(map.valid.empty() ? map.values.size() : std::count(map.valid.begin(), map.valid.end(), 1)));
    cut.seed = p.seed;
    r.ncut = normalized_cut(map, cut, progress);
    r.neuron_cluster = r.ncut.labels;
    fill_from_nearest(som.size, som.size, r.neuron_cluster);
    // Clusters are numbered by the segments the cut returned, without gaps: a segment with no
    // neuron would have no centre (fewer neurons with hits than clusters, under umatrix-hits).
    const int k = compact_labels(r.neuron_cluster);
    r.timings_s.ncut = seconds_since(t);
    progress.throw_if_cancelled("clustering");

    t = Clock::now();
    progress.report("assignment", 0);
    r.centres = cluster_centres(r.training.som, r.training.hits, r.neuron_cluster, k);
    if (p.centre_refinement > 0) r.refinement_iterations = refine_centres(r.training.som, r.training.hits, r.neuron_cluster, r.centres, p.centre_refinement);
    r.assignment = assign_gpu(ctx, r.features, r.centres);
    r.ids = cluster_ids(values.size(), r.voxels, r.assignment);
    r.clusters = summarize_clusters(ctx, volume, values, r.voxels, r.ids, k);
    std::vector<double> mean_intensity, mean_gradient;
    for (const auto& c : r.clusters) {
        mean_intensity.push_back(c.mean_intensity);
        mean_gradient.push_back(c.mean_gradient);
    }
    r.overview = overview_styles(r.centres, mean_intensity, mean_gradient, p.overview);
    progress.report("assignment", 1);
    r.timings_s.assignment = seconds_since(t);
    progress.throw_if_cancelled("clustering");

    t = Clock::now();
    r.overview_visibility = balance_overview(ctx, volume, r, p.overview, progress);
    r.timings_s.overview = seconds_since(t);
    r.timings_s.total = seconds_since(start);
    return r;
}

std::vector<std::string> clustering_warnings(const ClusterResult& result, const ClusterParams& params) {
    std::vector<std::string> out;
    const int k = static_cast<int>(result.clusters.size());
    if (k < params.clusters)
        out.push_back(std::to_string(params.clusters) + " clusters were asked for and " + std::to_string(k) +
                      " were found: the cut of the SOM's U-matrix gave no more (fewer neurons with hits, or parts that do not split further)");
    return out;
}

}  // namespace vistf
