// Host parts of the two-level clustering: background removal, features' parsing and
// normalisation, the sample, the SOM (batch and online, with the C++ BMU search), the
// U-matrix, centres (eq. 4.9), weight edits (Algorithm 1) against a full reassignment, label
// agreement, the MDS overview, and sessions (round trip and damaged files).
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "compute/preprocess/background.hpp"
#include "compute/cluster/cluster_assign.hpp"
#include "compute/cluster/cluster_images.hpp"
#include "compute/cluster/label_agreement.hpp"
#include "compute/cluster/overview.hpp"
#include "compute/cluster/session.hpp"
#include "compute/cluster/som.hpp"
#include "compute/cluster/two_level.hpp"
#include "engine/io/bytes.hpp"
#include "engine/util/errors.hpp"
#include "tests/support/rand_index.hpp"

using namespace vistf;

namespace {

Volume f32_volume(std::array<std::size_t, 3> dims, auto&& value) {
    Volume v;
    v.dims = dims;
    v.type = ScalarType::f32;
    v.source = "test volume";
    v.data.resize(v.voxel_count() * 4);
    for (std::size_t z = 0; z < dims[2]; ++z)
        for (std::size_t y = 0; y < dims[1]; ++y)
            for (std::size_t x = 0; x < dims[0]; ++x) {
                const float f = static_cast<float>(value(x, y, z));
                std::memcpy(v.data.data() + 4 * v.index(x, y, z), &f, 4);
            }
    return v;
}

// Two well separated Gaussian blobs in `dims` dimensions.
std::vector<float> blobs(std::size_t count, int dims, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> g(0, 0.3f);
    std::vector<float> s(count * dims);
    for (std::size_t j = 0; j < count; ++j)
        for (int d = 0; d < dims; ++d) s[j * dims + d] = g(rng) + (j % 2 ? 3.0f : -3.0f);
    return s;
}

}  // namespace

TEST(ClusterBackground, OtsuSplitsTwoModes) {
    std::vector<float> v;
    for (int i = 0; i < 1000; ++i) v.push_back(static_cast<float>(i % 2 ? 10 + i % 7 : 200 + i % 11));
    const double t = otsu_threshold(v, 10, 210);
    EXPECT_GT(t, 16);  // above the low mode (10..16), at most the high one's start
    EXPECT_LE(t, 200);
}

TEST(ClusterBackground, GrowsFromTheBorderOnlyAndKeepsEnclosedDarkRegions) {
    // Dark air, a bright shell, a dark cavity inside it.
    const Volume v = f32_volume({20, 20, 20}, [](std::size_t x, std::size_t y, std::size_t z) {
        const double r = std::hypot(x - 9.5, y - 9.5, z - 9.5);
        return r < 4 ? 0.0 : r < 8 ? 1000.0 : 0.0;
    });
    const auto values = voxel_values(v);
    const Background bg = remove_background(v, values, {});
    EXPECT_EQ(bg.rule, "otsu");
    EXPECT_EQ(bg.mask[v.index(0, 0, 0)], 1);
    EXPECT_EQ(bg.mask[v.index(10, 10, 10)], 0) << "the enclosed cavity is not background";
    EXPECT_EQ(bg.mask[v.index(10, 10, 3)], 0) << "the shell is not background";
    std::size_t background = 0;
    for (const auto m : bg.mask) background += m;
    EXPECT_EQ(background, bg.background_voxels);
    EXPECT_EQ(bg.background_voxels + bg.foreground_voxels, v.voxel_count());

    BackgroundParams off;
    off.enabled = false;
    EXPECT_EQ(remove_background(v, values, off).foreground_voxels, v.voxel_count());
    BackgroundParams high;
    high.threshold = 1e9;
    EXPECT_THROW(remove_background(v, values, high), InputError);
    BackgroundParams nan;
    nan.threshold = std::nan("");
    EXPECT_THROW(remove_background(v, values, nan), InvalidParameter);
}

TEST(ClusterFeatures, ParsesNamesAndRejectsUnknownOrRepeated) {
    const auto f = parse_features("int,gmag,kurt");
    ASSERT_EQ(f.size(), 3u);
    EXPECT_EQ(f[2], VoxelFeature::kurtosis);
    EXPECT_THROW(parse_features("int,colour"), InvalidParameter);
    EXPECT_THROW(parse_features("int,int"), InvalidParameter);
    FeatureParams p;
    p.neighbourhood = 4;
    EXPECT_THROW(validate(p), InvalidParameter);
}

TEST(ClusterFeatures, ReferenceStatisticsOfAKnownNeighbourhood) {
    // A 3x3x3 volume whose values are 0..26: the centre's neighbourhood is all of them.
    const Volume v = f32_volume({3, 3, 3}, [](std::size_t x, std::size_t y, std::size_t z) { return static_cast<double>(x + 3 * y + 9 * z); });
    const auto values = voxel_values(v);
    FeatureInput in{v.dims, v.spacing, &values, 0, 27, {13}};
    FeatureParams p;
    p.neighbourhood = 3;
    p.entropy_bins = 27;
    const FeatureTable t = voxel_features_reference(in, p);
    const float* f = t.row(0);
    EXPECT_FLOAT_EQ(f[0], 13);
    EXPECT_NEAR(f[1], std::sqrt(1.0 + 9 + 81), 1e-4);                 // gradient (1, 3, 9)
    EXPECT_NEAR(f[2], 0, 1e-5);                                        // linear: no curvature
    EXPECT_NEAR(f[3], 13, 1e-5);                                       // mean
    EXPECT_NEAR(f[4], std::sqrt((27.0 * 27 - 1) / 12), 1e-4);          // sd of 0..26
    EXPECT_NEAR(f[5], std::log2(27.0), 1e-5);                          // one value per bin
    EXPECT_NEAR(f[6], 0, 1e-5);                                        // symmetric
    EXPECT_NEAR(f[7], 3 - 6.0 * (27.0 * 27 + 1) / (5 * (27.0 * 27 - 1)), 1e-5);  // discrete uniform kurtosis
}

TEST(ClusterFeatures, NormalizationMapsToZeroMeanUnitDeviation) {
    FeatureTable t{4, 2, {1, 10, 2, 10, 3, 10, 4, 10}};
    const FeatureNormalization n = fit_normalization(t, "zscore");
    normalize(t, n);
    EXPECT_NEAR(t.row(0)[0], -1.5 / std::sqrt(1.25), 1e-6);
    EXPECT_EQ(t.row(0)[1], 0.0f) << "a constant feature maps to 0";
    EXPECT_THROW(fit_normalization(t, "robust"), InvalidParameter);
}

TEST(ClusterSample, SeededDistinctAndSized) {
    EXPECT_EQ(sample_size(1'000'000, 0.01, 20000), 20000u);
    EXPECT_EQ(sample_size(5'000'000, 0.01, 20000), 50000u);
    EXPECT_EQ(sample_size(5000, 0.01, 20000), 5000u);
    const auto a = sample_rows(100000, 3000, 7), b = sample_rows(100000, 3000, 7), c = sample_rows(100000, 3000, 8);
    EXPECT_EQ(a, b);
    EXPECT_NE(a, c);
    ASSERT_EQ(a.size(), 3000u);
    EXPECT_TRUE(std::is_sorted(a.begin(), a.end()));
    EXPECT_EQ(std::adjacent_find(a.begin(), a.end()), a.end());
}

TEST(ClusterSom, BatchTrainingOrdersTwoBlobsAndEndsNearSigmaOne) {
    const std::size_t count = 2000;
    const auto s = blobs(count, 3, 1);
    SomParams p;
    p.size = 12;
    const SomTraining t = train_som(nullptr, s, count, 3, p);
    EXPECT_NEAR(t.sigma_per_epoch.back(), 1.0, 1e-9);
    EXPECT_GT(t.sigma_per_epoch.front(), t.sigma_per_epoch.back());
    EXPECT_LT(t.quantization_error, 0.6);
    EXPECT_LT(t.topographic_error, 0.1);
    std::size_t hits = 0;
    for (const auto h : t.hits) hits += h;
    EXPECT_EQ(hits, count);
    const SomTraining again = train_som(nullptr, s, count, 3, p);
    EXPECT_EQ(again.som.weights, t.som.weights) << "deterministic";
    // The two blobs lie at two ends of the map: the U-matrix has a ridge between them.
    const auto u = u_matrix(t.som);
    EXPECT_GT(*std::max_element(u.begin(), u.end()), 5 * *std::min_element(u.begin(), u.end()));
}

TEST(ClusterSom, OnlineTrainingFollowsTheThesisSchedule) {
    const std::size_t count = 600;
    const auto s = blobs(count, 2, 2);
    SomParams p;
    p.size = 8;
    p.epochs = 5;
    p.mode = SomParams::Mode::online;
    p.seed = 3;
    const SomTraining t = train_som(nullptr, s, count, 2, p);
    EXPECT_LT(t.quantization_per_epoch.back(), t.quantization_per_epoch.front() + 1e-9);
    EXPECT_LT(t.quantization_error, 0.8);
    EXPECT_EQ(train_som(nullptr, s, count, 2, p).som.weights, t.som.weights);
    p.seed = 4;
    EXPECT_NE(train_som(nullptr, s, count, 2, p).som.weights, t.som.weights) << "the seed orders the samples";
}

TEST(ClusterCentres, HitWeightedMeansAndPlainMeansWithoutHits) {
    Som som;
    som.size = 2;
    som.dims = 1;
    som.weights = {0, 2, 10, 20};
    const ClusterCentres c = cluster_centres(som, {1, 3, 0, 0}, {0, 0, 1, 1}, 2);
    EXPECT_FLOAT_EQ(c.centre(0)[0], 1.5f);  // (0 * 1 + 2 * 3) / 4
    EXPECT_FLOAT_EQ(c.centre(1)[0], 15.0f); // no hits: plain mean
    EXPECT_THROW(cluster_centres(som, {1, 1, 1, 1}, {0, 0, 0, 0}, 0), InvalidParameter);
}

TEST(ClusterWeights, EditingEqualsAFullReassignmentOverTheInvolvedClusters) {
    std::mt19937 rng(11);
    std::normal_distribution<float> g(0, 1);
    FeatureTable t;
    t.rows = 5000;
    t.columns = 3;
    for (std::size_t i = 0; i < t.rows * 3; ++i) t.values.push_back(g(rng));
    ClusterCentres c;
    c.k = 9;
    c.dims = 3;
    for (int i = 0; i < 27; ++i) c.values.push_back(g(rng));
    c.weights.assign(9, 1.0f);
    for (const float w : {2.5f, 0.4f}) {
        ClusterCentres edited = c;
        std::vector<std::uint32_t> labels = assign_reference(t, c);
        const std::vector<int> selected{1, 4, 6};
        const std::size_t moved = edit_cluster_weight(t, labels, edited, 2, w, selected);
        EXPECT_GT(moved, 0u) << "weight " << w;
        // Full reassignment over {2} u selected of the rows that were in those clusters.
        const std::vector<std::uint32_t> before = assign_reference(t, c);
        for (std::size_t r = 0; r < t.rows; ++r) {
            const int own = static_cast<int>(before[r]);
            if (own != 1 && own != 2 && own != 4 && own != 6) {
                EXPECT_EQ(labels[r], before[r]);
                continue;
            }
            int best = 1;
            for (const int i : {1, 2, 4, 6})
                if (assignment_score(t.row(r), edited, i) < assignment_score(t.row(r), edited, best)) best = i;
            ASSERT_EQ(static_cast<int>(labels[r]), best) << "row " << r << ", weight " << w;
        }
    }
    std::vector<std::uint32_t> labels = assign_reference(t, c);
    ClusterCentres bad = c;
    EXPECT_THROW(edit_cluster_weight(t, labels, bad, 9, 2, {1}), InvalidParameter);
    EXPECT_THROW(edit_cluster_weight(t, labels, bad, 1, -2, {2}), InvalidParameter);
}

TEST(ClusterAgreement, PurityAndAdjustedRandOverLabelledForeground) {
    const std::vector<std::uint16_t> clusters{0, 1, 1, 2, 2, 2, 3, 3};
    const std::vector<std::int64_t> labels{5, 1, 1, 2, 2, 1, 0, 3};
    const LabelAgreement a = label_agreement(clusters, labels);
    EXPECT_EQ(a.scored_voxels, 6u);  // background cluster and unlabelled voxel left out
    EXPECT_DOUBLE_EQ(a.purity, 5.0 / 6.0);
    EXPECT_NEAR(a.adjusted_rand, test::adjusted_rand_index({1, 1, 2, 2, 1, 3}, {1, 1, 2, 2, 2, 3}), 1e-12);
    EXPECT_DOUBLE_EQ(label_agreement({1, 1, 2, 2}, {7, 7, 9, 9}).adjusted_rand, 1.0);
}

TEST(ClusterOverview, MdsKeepsTheOrderOfCollinearCentresAndStylesFollowEq411) {
    ClusterCentres c;
    c.k = 4;
    c.dims = 2;
    c.values = {3, 3, 0, 0, 1, 1, 7, 7};
    c.weights.assign(4, 1.0f);
    const std::vector<double> intensity{30, 0, 10, 70}, gradient{1, 1, 2, 1};
    const auto pos = mds_positions(c, intensity);
    EXPECT_NEAR(pos[1], 0.0, 1e-9);  // the darkest at 0
    EXPECT_NEAR(pos[3], 1.0, 1e-9);
    EXPECT_LT(pos[2], pos[0]);
    OverviewParams p;
    p.alpha = 0.4;
    p.beta = 0.05;
    const auto styles = overview_styles(c, intensity, gradient, p);
    EXPECT_NEAR(styles[1].opacity, 0.05, 1e-6);  // (int - min) x gmag = 0: beta
    EXPECT_NEAR(styles[3].opacity, 0.45, 1e-6);  // the largest product: alpha + beta
    p.alpha = 0.7;
    EXPECT_THROW(overview_styles(c, intensity, gradient, p), InvalidParameter);
}

namespace {

// CIELAB (D65) of an sRGB colour, written out here apart from the code under test.
std::array<double, 3> lab_of(const std::array<float, 3>& rgb) {
    double lin[3];
    for (int c = 0; c < 3; ++c) lin[c] = rgb[c] <= 0.04045 ? rgb[c] / 12.92 : std::pow((rgb[c] + 0.055) / 1.055, 2.4);
    const double xyz[3] = {(0.4124564 * lin[0] + 0.3575761 * lin[1] + 0.1804375 * lin[2]) / 0.95047, 0.2126729 * lin[0] + 0.7151522 * lin[1] + 0.0721750 * lin[2],
                           (0.0193339 * lin[0] + 0.1191920 * lin[1] + 0.9503041 * lin[2]) / 1.08883};
    double f[3];
    for (int c = 0; c < 3; ++c) f[c] = xyz[c] > 0.008856 ? std::cbrt(xyz[c]) : (903.3 * xyz[c] + 16) / 116;
    return {116 * f[1] - 16, 500 * (f[0] - f[1]), 200 * (f[1] - f[2])};
}

}  // namespace

// Issue 36: with the rainbow of MDS positions most of the engine CT's 35 clusters were
// near-identical greens. Here 35 centres crowd the middle of a line, as a CT's soft clusters do.
TEST(ClusterOverview, ColoursOfManyClustersAreFarApartInCielab) {
    ClusterCentres c;
    c.k = 35;
    c.dims = 2;
    std::vector<double> intensity, gradient;
    for (int i = 0; i < c.k; ++i) {
        const double t = i == 0 ? -10 : i == 1 ? 10 : std::tanh((i - 17) / 20.0);
        c.values.insert(c.values.end(), {static_cast<float>(t), static_cast<float>(0.01 * i)});
        intensity.push_back(t);
        gradient.push_back(1);
    }
    c.weights.assign(35, 1.0f);
    const auto styles = overview_styles(c, intensity, gradient, {});
    double closest = 1e9;
    for (int i = 0; i < c.k; ++i)
        for (int j = i + 1; j < c.k; ++j) {
            const auto a = lab_of(styles[i].rgb), b = lab_of(styles[j].rgb);
            closest = std::min(closest, std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]));
        }
    EXPECT_GT(closest, 25) << "two clusters' colours are hard to tell apart";
    // The hue order still follows MDS: the darkest cluster (0) gets the first colour, red.
    EXPECT_GT(styles[0].rgb[0], styles[0].rgb[1]);
    EXPECT_GT(styles[0].rgb[0], styles[0].rgb[2]);
}

TEST(ClusterImages, IdsSitDeepestInsideTheirClustersAndTheLegendHasARowEach) {
    // A 9 x 9 map: cluster 0 the left 3 columns, cluster 1 the rest, cluster 2 missing.
    const int m = 9;
    std::vector<int> labels(m * m);
    for (int r = 0; r < m; ++r)
        for (int col = 0; col < m; ++col) labels[r * m + col] = col < 3 ? 0 : 1;
    const auto where = cluster_label_neurons(labels, m, 3);
    EXPECT_EQ(where[0], (std::array<int, 2>{1, 1}));  // depth 2: the first of column 1's inner neurons
    EXPECT_EQ(where[1], (std::array<int, 2>{2, 5}));  // depth 3 in columns 5-6, rows 2-6: the first of them
    EXPECT_EQ(where[2], (std::array<int, 2>{-1, -1}));
    std::vector<ClusterSummary> sizes(3, ClusterSummary{10, 1, 2});
    const std::vector<ClusterStyle> styles{{{1, 0, 0}, 0.1f}, {{0, 1, 0}, 0.1f}, {{0, 0, 1}, 0.1f}};
    const RgbaImage legend = cluster_legend_image(sizes, styles, "three clusters");
    EXPECT_GE(legend.height, 4u * 20u);
    // Cluster 2's swatch (third row) is blue.
    bool blue = false;
    for (std::size_t i = 0; i + 3 < legend.rgba.size(); i += 4) blue |= legend.rgba[i] == 0 && legend.rgba[i + 1] == 0 && legend.rgba[i + 2] == 1;
    EXPECT_TRUE(blue);
}

namespace {

ClusterSession small_session() {
    ClusterSession s;
    s.input = "/data/x.nii.gz";
    s.dims = {3, 2, 2};
    s.features.features = {VoxelFeature::intensity, VoxelFeature::gradient};
    s.normalization = {"zscore", {1, 2}, {3, 4}};
    s.background_rule = "otsu";
    s.background_threshold = 12.5;
    s.nonbackground_voxels = 10;
    s.som.size = 2;
    s.som.dims = 2;
    s.som.weights = {0, 1, 2, 3, 4, 5, 6, 7};
    s.hits = {1, 0, 4, 5};
    s.neuron_cluster = {0, 0, 1, 1};
    s.centres = {2, 2, {0.5f, 1, 5, 6}, {1, 2}};
    s.clusters = {{4, 10, 0.5}, {6, 100, 2}};
    s.overview = {{{1, 0, 0}, 0.1f}, {{0, 0, 1}, 0.3f}};
    s.ids = {0, 1, 1, 2, 2, 2, 1, 1, 2, 2, 2, 1};
    s.structures = {{"bone", {1}, {1, 1, 0.8f}, 0.4f}};
    s.seed = 9;
    return s;
}

}  // namespace

TEST(ClusterSession, RoundTripsAndRejectsDamagedFiles) {
    const auto dir = std::filesystem::temp_directory_path() / "vistf_session_test";
    std::filesystem::create_directories(dir);
    const auto path = dir / "s.json";
    const ClusterSession s = small_session();
    save_session(path, s);
    const ClusterSession t = load_session(path);
    EXPECT_EQ(t.ids, s.ids);
    EXPECT_EQ(t.som.weights, s.som.weights);
    EXPECT_EQ(t.hits, s.hits);
    EXPECT_EQ(t.neuron_cluster, s.neuron_cluster);
    EXPECT_EQ(t.centres.values, s.centres.values);
    EXPECT_EQ(t.centres.weights, s.centres.weights);
    ASSERT_EQ(t.structures.size(), 1u);
    EXPECT_EQ(t.structures[0].clusters, std::vector<int>{1});
    EXPECT_EQ(t.normalization.scale, s.normalization.scale);
    EXPECT_EQ(t.seed, 9u);

    const io::Bytes json = io::read_file(path), som = io::read_file(session_som_path(path)), ids = io::read_file(session_ids_path(path));
    const std::string text(io::as_text(json));
    auto expect_input_error = [&](const std::string& j, const io::Bytes& a, const io::Bytes& b, const char* what) {
        try {
            parse_session(j, a, b, "s.json");
            ADD_FAILURE() << what << ": accepted";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("s.json"), std::string::npos) << what << ": " << e.what();
        }
    };
    expect_input_error(text.substr(0, text.size() / 2), som, ids, "truncated JSON");
    expect_input_error(text, io::Bytes(som.begin(), som.end() - 3), ids, "truncated SOM sidecar");
    expect_input_error(text, som, io::Bytes(ids.begin(), ids.end() - 2), "truncated ids sidecar");
    io::Bytes wrong(som);
    wrong[0] = std::byte{'X'};
    expect_input_error(text, wrong, ids, "wrong sidecar header");
    io::Bytes big_id(ids);
    big_id[big_id.size() - 2] = std::byte{9};
    expect_input_error(text, som, big_id, "cluster id beyond k");
    std::string bad_weight = text;
    bad_weight.replace(bad_weight.find("\"weight\": 1"), 11, "\"weight\": -1");
    expect_input_error(bad_weight, som, ids, "negative weight");
    std::string bad_structure = text;
    bad_structure.replace(bad_structure.find("\"clusters\": [\n    2"), 19, "\"clusters\": [\n    7");
    expect_input_error(bad_structure, som, ids, "structure with an unknown cluster");
    std::filesystem::remove_all(dir);
}

TEST(ClusterSession, TheFuzzSeedIsAValidSession) {
    // tests/corpus/session/tiny.session: what fuzz_session starts from must parse.
    const io::Bytes all = io::read_file(std::filesystem::path(VISTF_SOURCE_DIR) / "tests/corpus/session/tiny.session");
    const std::string text(io::as_text(all)), cut("\n--8<--\n");
    const std::size_t a = text.find(cut), b = text.find(cut, a + cut.size());
    ASSERT_NE(b, std::string::npos);
    auto bytes = [&](std::size_t from, std::size_t to) { return io::Bytes(all.begin() + static_cast<std::ptrdiff_t>(from), all.begin() + static_cast<std::ptrdiff_t>(to)); };
    const ClusterSession s = parse_session(text.substr(0, a), bytes(a + cut.size(), b), bytes(b + cut.size(), all.size()), "tiny.session");
    EXPECT_EQ(s.centres.k, 2);
    EXPECT_EQ(s.structures.size(), 1u);
    EXPECT_EQ(s.ids.size(), 1000u);
}
