// Two-level clustering, quality and time. For a volume with a label volume: purity and ARI
// of vistf's clusters beside k-means (Lloyd, k-means++ seeding) on the very same normalised
// features and k, and beside k-means on intensity alone, each over seeds 0, 1, 2. Without
// labels, the pipeline's stage timings only. Prints one JSON object.
// Usage: cluster_bench VOLUME [LABELS|-] [--features LIST] [--clusters K] [--som M] [--seeds N]
//        [--second-level umatrix|umatrix-hits] [--refine N] [--dump-sample S.npy]
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "compute/cluster/label_agreement.hpp"
#include "compute/cluster/two_level.hpp"
#include "engine/io/map_io.hpp"
#include "engine/io/volume_reader.hpp"
#include "engine/util/parallel.hpp"

using namespace vistf;

namespace {

// Lloyd's k-means with k-means++ seeding; returns a label per row.
std::vector<std::uint32_t> kmeans(const FeatureTable& t, int k, std::uint32_t seed, int iterations = 100) {
    const int d = t.columns;
    std::mt19937_64 rng(seed);
    std::vector<float> c(static_cast<std::size_t>(k) * d);
    std::vector<double> nearest(t.rows, std::numeric_limits<double>::infinity());
    auto dist = [&](std::size_t r, const float* centre) {
        double s = 0;
        for (int j = 0; j < d; ++j) s += (t.row(r)[j] - centre[j]) * static_cast<double>(t.row(r)[j] - centre[j]);
        return s;
    };
    std::size_t pick = rng() % t.rows;
    for (int i = 0; i < k; ++i) {
        std::copy_n(t.row(pick), d, c.data() + static_cast<std::size_t>(i) * d);
        double total = 0;
        for (std::size_t r = 0; r < t.rows; ++r) {
            nearest[r] = std::min(nearest[r], dist(r, c.data() + static_cast<std::size_t>(i) * d));
            total += nearest[r];
        }
        double u = std::uniform_real_distribution<double>(0, total)(rng);
        for (pick = 0; pick + 1 < t.rows && u > nearest[pick]; ++pick) u -= nearest[pick];
    }
    std::vector<std::uint32_t> label(t.rows, 0);
    for (int it = 0; it < iterations; ++it) {
        std::atomic<std::size_t> changed{0};
        parallel_ranges(t.rows, [&](std::size_t b, std::size_t e) {
            std::size_t local = 0;
            for (std::size_t r = b; r < e; ++r) {
                double best = std::numeric_limits<double>::infinity();
                std::uint32_t l = 0;
                for (int i = 0; i < k; ++i) {
                    const double s = dist(r, c.data() + static_cast<std::size_t>(i) * d);
                    if (s < best) {
                        best = s;
                        l = static_cast<std::uint32_t>(i);
                    }
                }
                local += label[r] != l;
                label[r] = l;
            }
            changed += local;
        });
        std::vector<double> sum(c.size(), 0.0), n(static_cast<std::size_t>(k), 0.0);
        for (std::size_t r = 0; r < t.rows; ++r) {
            for (int j = 0; j < d; ++j) sum[label[r] * d + j] += t.row(r)[j];
            n[label[r]] += 1;
        }
        for (int i = 0; i < k; ++i)
            if (n[i] > 0)
                for (int j = 0; j < d; ++j) c[static_cast<std::size_t>(i) * d + j] = static_cast<float>(sum[static_cast<std::size_t>(i) * d + j] / n[i]);
        if (it > 0 && changed == 0) break;
    }
    return label;
}

LabelAgreement score(const std::vector<std::uint32_t>& voxels, const std::vector<std::uint32_t>& assignment, const std::vector<std::int64_t>& labels) {
    return label_agreement(cluster_ids(labels.size(), voxels, assignment), labels);
}

nlohmann::json summary(const std::vector<LabelAgreement>& runs) {
    double p = 0, a = 0;
    nlohmann::json each = nlohmann::json::array();
    for (const auto& r : runs) {
        p += r.purity;
        a += r.adjusted_rand;
        each.push_back({{"purity", r.purity}, {"adjusted_rand", r.adjusted_rand}});
    }
    return {{"purity", p / runs.size()}, {"adjusted_rand", a / runs.size()}, {"runs", each}};
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: cluster_bench VOLUME [LABELS|-] [--features LIST] [--clusters K] [--som M] [--seeds N]\n");
        return 2;
    }
    ClusterParams p;
    int seeds = 3;
    std::string dump_sample;  // the normalised training sample of seed 0, for the NumPy peer
    std::string labels_path = argc > 2 && argv[2][0] != '-' ? argv[2] : "";
    for (int i = 2; i + 1 < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--features") p.features.features = parse_features(argv[++i]);
        else if (a == "--clusters") p.clusters = std::atoi(argv[++i]);
        else if (a == "--som") p.som.size = std::atoi(argv[++i]);
        else if (a == "--seeds") seeds = std::atoi(argv[++i]);
        else if (a == "--refine") p.centre_refinement = std::atoi(argv[++i]);
        else if (a == "--dump-sample") dump_sample = argv[++i];
        else if (a == "--second-level") {
            const std::string v = argv[++i];
            using L = ClusterParams::SecondLevel;
            p.second_level = v == "umatrix-hits" ? L::umatrix_hits : L::umatrix;
        }
    }
    const Volume volume = io::read_volume(argv[1]);
    std::vector<std::int64_t> labels;
    if (!labels_path.empty()) {
        const Volume l = io::read_volume(labels_path);
        for (std::size_t i = 0; i < l.voxel_count(); ++i) labels.push_back(static_cast<std::int64_t>(l.value(i)));
    }
    gpu::Context ctx(gpu::with_environment({}));
    nlohmann::json out{{"volume", argv[1]}, {"labels", labels_path}, {"device", ctx.device_name()}, {"clusters", p.clusters}, {"som", p.som.size}};
    std::vector<LabelAgreement> ours, km, km_int;
    std::vector<nlohmann::json> timings;
    for (int seed = 0; seed < seeds; ++seed) {
        p.seed = static_cast<std::uint32_t>(seed);
        const ClusterResult r = run_clustering(ctx, volume, p);
        timings.push_back({{"region_growing", r.timings_s.region_growing}, {"features", r.timings_s.features}, {"som", r.timings_s.som},
                           {"ncut", r.timings_s.ncut}, {"assignment", r.timings_s.assignment}, {"total", r.timings_s.total}});
        if (seed == 0 && !dump_sample.empty()) {
            const auto rows = sample_rows(r.features.rows, sample_size(r.features.rows, p.sample_fraction, p.sample_floor), p.seed);
            io::Map2D m{r.features.columns, static_cast<int>(rows.size()), {}};
            for (const auto row : rows) m.values.insert(m.values.end(), r.features.row(row), r.features.row(row) + r.features.columns);
            io::write_npy(dump_sample, m);
        }
        if (labels.empty()) continue;
        ours.push_back(score(r.voxels, r.assignment, labels));
        const auto kml = kmeans(r.features, r.centres.k, p.seed);
        km.push_back(score(r.voxels, kml, labels));
        auto sizes = [&](const std::vector<std::uint32_t>& a) {
            std::vector<std::size_t> n(static_cast<std::size_t>(r.centres.k), 0);
            for (const auto l : a) n[l] += 1;
            std::sort(n.rbegin(), n.rend());
            return n;
        };
        if (seed == 0) out["sizes"] = {{"two_level", sizes(r.assignment)}, {"kmeans", sizes(kml)}};
        FeatureTable intensity;
        intensity.rows = r.features.rows;
        intensity.columns = 1;
        const auto it = std::find(p.features.features.begin(), p.features.features.end(), VoxelFeature::intensity);
        const std::size_t col = it == p.features.features.end() ? 0 : static_cast<std::size_t>(it - p.features.features.begin());
        for (std::size_t row = 0; row < r.features.rows; ++row) intensity.values.push_back(r.features.row(row)[col]);
        km_int.push_back(score(r.voxels, kmeans(intensity, r.centres.k, p.seed), labels));
        out["nonbackground_voxels"] = r.background.foreground_voxels;
    }
    out["timings_s"] = timings;
    if (!labels.empty()) {
        out["two_level"] = summary(ours);
        out["kmeans_same_features"] = summary(km);
        out["kmeans_intensity"] = summary(km_int);
    }
    std::printf("%s\n", out.dump(1).c_str());
    return 0;
}
