// The rule-enhanced TF's host side: rules and their text, the GA's fast fitness against a
// literal evaluation of eq. 5.2, a planted problem the GA must solve exactly, determinism,
// the refinement (Algorithm 2), the interval baseline, labels, templates and the NIfTI writer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <numeric>
#include <random>

#include "compute/rules/growing_components.hpp"
#include "compute/rules/interval_baseline.hpp"
#include "compute/rules/refinement.hpp"
#include "compute/rules/rule_ga.hpp"
#include "compute/rules/rule_template.hpp"
#include "compute/rules/template_fit.hpp"
#include "compute/rules/rules.hpp"
#include "compute/rules/slice_labels.hpp"
#include "engine/io/nifti_writer.hpp"
#include "engine/io/volume_reader.hpp"
#include "engine/render/image_io.hpp"
#include "engine/util/errors.hpp"
#include "tests/support/paths.hpp"

using namespace vistf;

namespace {

RuleSpace small_space() { return {{RuleAttribute::intensity, RuleAttribute::std_dev}, 4, 5}; }

Signatures random_signatures(const RuleSpace& s, std::size_t rows, std::uint32_t seed) {
    std::mt19937 rng(seed);
    Signatures sig;
    sig.groups = s.groups();
    sig.intervals.resize(rows * static_cast<std::size_t>(s.groups()));
    for (auto& v : sig.intervals) v = static_cast<std::uint8_t>(rng() % s.frequency_bins);
    return sig;
}

}  // namespace

TEST(Rules, IndexAndTextFollowTheThesisForm) {
    const RuleSpace s{{RuleAttribute::intensity, RuleAttribute::gradient}, 10, 10};
    EXPECT_EQ(s.rule_count(), 200);
    const Rule r{1, 3, 2};
    EXPECT_EQ(rule_at(s, rule_index(s, r)), r);
    EXPECT_EQ(rule_text(s, Rule{0, 0, 1}), "<Intensity: [0, 0.1]> and <Frequency: [10%, 20%]> => target");
    EXPECT_EQ(rule_text(s, r), "<Gradient: [0.3, 0.4]> and <Frequency: [20%, 30%]> => target");
    const auto masks = rule_masks(s, {r, Rule{1, 3, 5}});
    EXPECT_EQ(masks[13], (1u << 2) | (1u << 5));
    EXPECT_THROW(parse_attributes("int,int"), InvalidParameter);
    EXPECT_THROW(parse_attributes("int,hue"), InvalidParameter);
}

TEST(RuleGa, FastFitnessEqualsTheLiteralEquation) {
    const RuleSpace s = small_space();
    const Signatures sig = random_signatures(s, 3001, 4);
    std::vector<std::uint8_t> target(3001);
    for (std::size_t r = 0; r < target.size(); ++r) target[r] = (sig.row(r)[0] + sig.row(r)[5]) % 3 == 0;
    const RuleFitness fit(s, sig, target);
    std::mt19937 rng(1);
    for (int trial = 0; trial < 50; ++trial) {
        std::vector<std::uint8_t> g(fit.candidates().size());
        for (auto& b : g) b = rng() % 4 == 0;
        const Confusion fast = fit.confusion(g), slow = confusion_direct(s, sig, target, fit.rules(g));
        EXPECT_EQ(fast.tp, slow.tp);
        EXPECT_EQ(fast.fp, slow.fp);
        EXPECT_EQ(fast.tn, slow.tn);
        EXPECT_EQ(fast.fn, slow.fn);
        EXPECT_DOUBLE_EQ(fast.sum_tp, slow.sum_tp);
        EXPECT_DOUBLE_EQ(fast.sum_fp, slow.sum_fp);
        EXPECT_DOUBLE_EQ(fit(g), rule_fitness(slow));
    }
    // Eq. 5.2 by hand: 6 TP with n_s = 1, 2 FP with n_s = 1, 10 TN, 4 FN.
    Confusion c{6, 2, 10, 4, 6, 2};
    EXPECT_DOUBLE_EQ(rule_fitness(c), 6.0 / 8 + 10.0 / 14 - 4.0 / 10 - 2.0 / 12);
}

TEST(RuleGa, RecoversAPlantedRuleSetWithFitnessTwo) {
    const RuleSpace s = small_space();
    const Signatures sig = random_signatures(s, 4000, 8);
    const std::vector<Rule> planted{{0, 1, 3}, {1, 2, 0}, {1, 3, 4}};
    std::vector<std::uint8_t> target(4000);
    for (std::size_t r = 0; r < target.size(); ++r) target[r] = satisfied_rules(s, sig.row(r), planted) > 0;
    const RuleFitness fit(s, sig, target);
    GaParams p;
    p.seed = 3;
    const GaResult a = run_ga(fit, p);
    EXPECT_DOUBLE_EQ(a.best_fitness, 2.0);
    EXPECT_EQ(fit.rules(a.best), planted);  // only the planted rules never fire on a non-target
    ASSERT_FALSE(a.fitness_curve.empty());
    for (std::size_t g = 1; g < a.fitness_curve.size(); ++g) EXPECT_GE(a.fitness_curve[g], a.fitness_curve[g - 1]);  // elitist
    // The same seed, the same run; another seed, the same answer by another path.
    const GaResult b = run_ga(fit, p);
    EXPECT_EQ(a.best, b.best);
    EXPECT_EQ(a.fitness_curve, b.fitness_curve);
    p.seed = 4;
    const GaResult c = run_ga(fit, p);
    EXPECT_DOUBLE_EQ(c.best_fitness, 2.0);
    EXPECT_NE(a.fitness_curve, c.fitness_curve);
}

TEST(RuleGa, RefusesSamplesWithoutBothKinds) {
    const RuleSpace s = small_space();
    const Signatures sig = random_signatures(s, 10, 1);
    EXPECT_THROW(RuleFitness(s, sig, std::vector<std::uint8_t>(10, 1)), InputError);
    EXPECT_THROW(RuleFitness(s, sig, std::vector<std::uint8_t>(10, 0)), InputError);
    GaParams p;
    p.crossover = 1.5;
    EXPECT_THROW(validate(p), InvalidParameter);
}

TEST(Refinement, ComponentsRanksAndChoice) {
    // z slices of 6 x 5: two blobs in slice 1, the heavier on the left; slice 2 joins the right one.
    const std::array<std::size_t, 3> dims{6, 5, 3};
    std::vector<std::uint8_t> counts(90, 0);
    auto at = [&](std::size_t x, std::size_t y, std::size_t z) -> std::uint8_t& { return counts[x + 6 * (y + 5 * z)]; };
    at(0, 0, 1) = 3, at(1, 0, 1) = 3, at(0, 1, 1) = 3;  // weight 9
    at(4, 3, 1) = 2, at(5, 3, 1) = 2;                    // weight 4
    at(4, 3, 2) = 1, at(4, 4, 2) = 1;
    const auto rank = slice_component_ranks(counts, dims, 2);
    EXPECT_EQ(rank[0 + 6 * (0 + 5 * 1)], 0u);
    EXPECT_EQ(rank[4 + 6 * (3 + 5 * 1)], 1u);
    EXPECT_EQ(rank[4 + 6 * (3 + 5 * 2)], 0u);
    std::vector<std::uint8_t> mask(90);
    for (std::size_t i = 0; i < 90; ++i) mask[i] = counts[i] > 0;
    // Largest: the right blob (4 voxels over 2 slices) beats the left (3).
    auto largest = pick_component(mask, dims, {});
    EXPECT_EQ(std::count(largest.begin(), largest.end(), 1), 4);
    // With a labelled target on the left blob, the left one wins.
    std::vector<std::uint8_t> target(90, 0);
    target[0 + 6 * (0 + 5 * 1)] = 1;
    auto picked = pick_component(mask, dims, target);
    EXPECT_EQ(std::count(picked.begin(), picked.end(), 1), 3);
    EXPECT_EQ(picked[0 + 6 * (0 + 5 * 1)], 1);
}

TEST(Refinement, ThesisAndLearnedModes) {
    // A true target (a box) with rule counts 3 inside, a speckle of count 1 around, and a
    // disconnected decoy of count 3.
    const std::array<std::size_t, 3> dims{20, 20, 10};
    std::vector<std::uint8_t> counts(4000, 0), truth(4000, 0);
    std::mt19937 rng(2);
    for (std::size_t z = 0; z < 10; ++z)
        for (std::size_t y = 0; y < 20; ++y)
            for (std::size_t x = 0; x < 20; ++x) {
                const std::size_t i = x + 20 * (y + 20 * z);
                if (x >= 4 && x < 12 && y >= 4 && y < 12 && z >= 2 && z < 8) counts[i] = 3, truth[i] = 1;
                else if (x >= 15 && y >= 15) counts[i] = 3;
                else if (rng() % 5 == 0) counts[i] = 1;
            }
    SliceLabels labels;
    labels.axis = 2;
    labels.slices = {3, 6};
    labels.target = truth;
    for (const RefineMode mode : {RefineMode::thesis, RefineMode::learned}) {
        RefineParams p;
        p.mode = mode;
        const RefineResult r = refine_counts(counts, dims, &labels, {}, p);
        EXPECT_EQ(r.threshold, mode == RefineMode::thesis ? 3 : 2);  // thesis: round(mean) = 3; learned: lowest t with the best Dice
        const Agreement a = agreement(r.refined, truth);
        EXPECT_DOUBLE_EQ(a.dice, 1.0) << (mode == RefineMode::thesis ? "thesis" : "learned");
        EXPECT_DOUBLE_EQ(r.labelled_dice, 1.0);
    }
    // Without labels: the template's threshold and the largest component (the box, 384 voxels, over the decoy's 250).
    RefineParams p;
    p.threshold = 3;
    const RefineResult r = refine_counts(counts, dims, nullptr, {}, p);
    EXPECT_DOUBLE_EQ(agreement(r.refined, truth).dice, 1.0);
    p.mode = RefineMode::learned;
    EXPECT_THROW(refine_counts(counts, dims, nullptr, {}, p), UsageError);
    // A template's learned refinement, with or without labels: its threshold and n_sel2D as given.
    RefineParams given;
    given.mode = RefineMode::from_template;
    given.threshold = 2;
    given.sel2d = 1;
    for (const SliceLabels* l : {static_cast<const SliceLabels*>(nullptr), static_cast<const SliceLabels*>(&labels)}) {
        const RefineResult t = refine_counts(counts, dims, l, {}, given);
        EXPECT_EQ(t.threshold, 2);
        EXPECT_EQ(t.sel2d, 1);
        EXPECT_DOUBLE_EQ(agreement(t.refined, truth).dice, 1.0);
    }
    given.sel2d.reset();
    EXPECT_THROW(refine_counts(counts, dims, nullptr, {}, given), std::invalid_argument);
}

TEST(Refinement, AgreementCounts) {
    const Agreement a = agreement({1, 1, 0, 0, 1}, {1, 0, 1, 0, 1});
    EXPECT_DOUBLE_EQ(a.dice, 2.0 * 2 / 6);
    EXPECT_DOUBLE_EQ(a.precision, 2.0 / 3);
    EXPECT_DOUBLE_EQ(a.recall, 2.0 / 3);
}

TEST(IntervalBaseline, FindsTheTargetInterval) {
    const std::array<std::size_t, 3> dims{10, 10, 4};
    std::vector<float> values(400, 0.0f);
    std::vector<std::uint8_t> truth(400, 0);
    for (std::size_t i = 0; i < 400; ++i) {
        const std::size_t x = i % 10;
        values[i] = x < 3 ? 10.0f : x < 7 ? 50.0f : 90.0f;
        truth[i] = x >= 3 && x < 7;
    }
    values[0] = 0.0f;
    values[1] = 100.0f;
    SliceLabels labels{2, {1}, truth};
    const IntervalBaseline b = interval_baseline(values, dims, labels, {});
    EXPECT_DOUBLE_EQ(b.labelled_dice, 1.0);
    EXPECT_LE(b.lo, 50.0);
    EXPECT_GT(b.hi, 50.0);
    EXPECT_EQ(b.target, truth);
}

TEST(SliceLabels, FromVolumeAndPngs) {
    Volume mask;
    mask.dims = {4, 3, 5};
    mask.type = ScalarType::u8;
    mask.data.assign(60, std::byte{0});
    mask.data[mask.index(1, 2, 3)] = std::byte{2};
    mask.data[mask.index(2, 2, 3)] = std::byte{1};
    const SliceLabels any = labels_from_volume(mask, 2, {3}, std::nullopt, "m.nii");
    EXPECT_EQ(any.target[mask.index(1, 2, 3)], 1);
    EXPECT_EQ(any.target[mask.index(2, 2, 3)], 1);
    const SliceLabels two = labels_from_volume(mask, 2, {3}, 2.0, "m.nii");
    EXPECT_EQ(two.target[mask.index(2, 2, 3)], 0);
    EXPECT_THROW(labels_from_volume(mask, 2, {1}, std::nullopt, "m.nii"), InputError);  // no target on slice 1
    EXPECT_THROW(labels_from_volume(mask, 2, {7}, std::nullopt, "m.nii"), InputError);  // outside the grid
    EXPECT_THROW(labels_from_volume(mask, 2, {3, 3}, std::nullopt, "m.nii"), UsageError);
    // A PNG of a y slice: columns x, rows z.
    const auto dir = test::scratch_dir();
    std::vector<std::uint8_t> rgba(4 * 4 * 5, 0);
    for (std::size_t p = 0; p < 20; ++p) rgba[4 * p + 3] = 255;
    rgba[4 * (3 * 4 + 1) + 0] = 255;  // column 1, row 3
    write_png(dir / "y2.png", 4, 5, rgba);
    const SliceLabels png = labels_from_pngs(mask.dims, 1, {2}, {dir / "y2.png"});
    EXPECT_EQ(png.target[mask.index(1, 2, 3)], 1);
    EXPECT_EQ(std::count(png.target.begin(), png.target.end(), 1), 1);
    write_png(dir / "wrong.png", 5, 4, rgba);
    EXPECT_THROW(labels_from_pngs(mask.dims, 1, {2}, {dir / "wrong.png"}), InputError);
    EXPECT_THROW(labels_from_pngs(mask.dims, 1, {0, 2}, {dir / "y2.png"}), UsageError);  // one PNG per slice
    EXPECT_THROW(parse_slices("3,x"), UsageError);
    EXPECT_THROW(parse_axis("w"), UsageError);
}

TEST(RuleTemplate, RoundTripsAndRefusesMalformedFiles) {
    RuleTemplate t;
    t.attributes.attributes = {RuleAttribute::intensity, RuleAttribute::size};
    t.frequency.axis = 1;
    t.rules = {{0, 3, 4}, {1, 0, 9}};
    t.mean_target = 2;
    t.fitness = 1.5;
    t.background_threshold = 12.5;
    const auto dir = test::scratch_dir();
    save_rule_template(dir / "r.json", t);
    const RuleTemplate back = load_rule_template(dir / "r.json");
    EXPECT_EQ(back.rules, t.rules);
    EXPECT_EQ(back.attributes.attributes, t.attributes.attributes);
    EXPECT_EQ(back.frequency.axis, 1);
    EXPECT_EQ(back.mean_target, 2);
    EXPECT_EQ(back.background_threshold, 12.5);
    const nlohmann::json good = to_json(t);
    auto broken = [&](auto edit) {
        nlohmann::json j = good;
        edit(j);
        return j;
    };
    for (const auto& j : {broken([](nlohmann::json& j) { j["format"] = "x"; }), broken([](nlohmann::json& j) { j["value_bins"] = 40; }),
                          broken([](nlohmann::json& j) { j["selected_rules"][0]["value_bin"] = 10; }),
                          broken([](nlohmann::json& j) { j["selected_rules"][0]["attribute"] = "gmag"; }),
                          broken([](nlohmann::json& j) { j["selected_rules"] = nlohmann::json::array(); }),
                          broken([](nlohmann::json& j) { j["window"] = 4; }), broken([](nlohmann::json& j) { j["axis"] = "w"; }),
                          broken([](nlohmann::json& j) { j.erase("mean_target"); }),
                          broken([](nlohmann::json& j) { j["selected_rules"].push_back(j["selected_rules"][0]); })})
        EXPECT_THROW(parse_rule_template(j, "r.json"), InputError) << j.dump();
    EXPECT_THROW(parse_rule_template_text("{", "r.json"), InputError);
}

// The learned refinement and the learning volume's profile round-trip; a template without them
// (written before they were stored) still reads; damaged ones are refused.
TEST(RuleTemplate, StoresTheLearnedRefinementAndTheTrainingProfile) {
    RuleTemplate t;
    t.attributes.attributes = {RuleAttribute::intensity, RuleAttribute::gradient};
    t.frequency.value_bins = 4;
    t.rules = {{0, 3, 4}};
    t.refinement = LearnedRefinement{2, 5, 0.93};
    t.training = TrainingProfile{{{0.5, 0.25, 0.25, 0}, {0.1, 0.2, 0.3, 0.4}}, 0.125};
    const nlohmann::json good = nlohmann::json::parse(to_json(t).dump());  // as read from a file
    const RuleTemplate back = parse_rule_template(good, "r.json");
    ASSERT_TRUE(back.refinement && back.training);
    EXPECT_EQ(back.refinement->threshold, 2);
    EXPECT_EQ(back.refinement->sel2d, 5);
    EXPECT_DOUBLE_EQ(back.refinement->labelled_dice, 0.93);
    EXPECT_EQ(back.training->attribute_histograms, t.training->attribute_histograms);
    EXPECT_DOUBLE_EQ(back.training->target_share, 0.125);
    nlohmann::json old = good;
    old.erase("refinement");
    old.erase("training");
    const RuleTemplate before = parse_rule_template(old, "r.json");
    EXPECT_FALSE(before.refinement || before.training);
    auto broken = [&](auto edit) {
        nlohmann::json j = good;
        edit(j);
        return j;
    };
    for (const auto& j : {broken([](nlohmann::json& j) { j["refinement"]["threshold"] = 0; }),
                          broken([](nlohmann::json& j) { j["refinement"]["labelled_dice"] = 1.5; }),
                          broken([](nlohmann::json& j) { j["refinement"] = 3; }),
                          broken([](nlohmann::json& j) { j["training"]["attribute_histograms"]["int"] = {0.5, 0.5, 0.5, 0}; }),
                          broken([](nlohmann::json& j) { j["training"]["attribute_histograms"]["gmag"] = {1, 0}; }),
                          broken([](nlohmann::json& j) { j["training"]["attribute_histograms"].erase("gmag"); }),
                          broken([](nlohmann::json& j) { j["training"]["target_share"] = -0.1; })})
        EXPECT_THROW(parse_rule_template(j, "r.json"), InputError) << j.dump();
}

// How well a template fits: D_JS per attribute and the target's share against the bounds.
TEST(TemplateFit, MeasuresDistanceAndShareAgainstTheBounds) {
    RuleTemplate t;
    t.attributes.attributes = {RuleAttribute::intensity, RuleAttribute::std_dev};
    t.frequency.value_bins = 4;
    t.training = TrainingProfile{{{0.25, 0.25, 0.25, 0.25}, {0.7, 0.3, 0, 0}}, 0.2};
    const TemplateFit same = template_fit(t, t.training->attribute_histograms, 0.2);
    EXPECT_FALSE(same.poor);
    for (const auto& a : same.attributes) EXPECT_DOUBLE_EQ(a.js_divergence, 0.0);
    EXPECT_TRUE(template_fit_warnings(same).empty());
    // The std distribution moved up two bins: far; the intensity the same.
    const TemplateFit moved = template_fit(t, {{0.25, 0.25, 0.25, 0.25}, {0, 0, 0.7, 0.3}}, 0.25);
    EXPECT_TRUE(moved.poor);
    EXPECT_GT(moved.attributes[1].js_divergence, kTemplateFitMaxDivergence);
    const auto w = template_fit_warnings(moved);
    ASSERT_EQ(w.size(), 1u);
    EXPECT_NE(w[0].find("std"), std::string::npos) << w[0];
    EXPECT_EQ(w[0].find("int ("), std::string::npos) << w[0];
    // A target five times the learning share.
    const TemplateFit big = template_fit(t, t.training->attribute_histograms, 1.0);
    EXPECT_TRUE(big.poor);
    const auto s = template_fit_warnings(big);
    ASSERT_EQ(s.size(), 1u);
    EXPECT_NE(s[0].find("100.0%"), std::string::npos) << s[0];
    EXPECT_NE(s[0].find("20.0%"), std::string::npos) << s[0];
    // The histograms of a binned volume: background left out, one row per attribute.
    const auto h = attribute_histograms({0x0100u, 0x0302u, 0x0302u, 0x0000u}, {0, 0, 0, 1}, 2, 4);
    EXPECT_EQ(h[0], (std::vector<double>{1.0 / 3, 0, 2.0 / 3, 0}));
    EXPECT_EQ(h[1], (std::vector<double>{0, 1.0 / 3, 0, 2.0 / 3}));
    EXPECT_DOUBLE_EQ(target_share({1, 0, 1, 1}, {0, 0, 0, 1}), 2.0 / 3);
}

TEST(NiftiWriter, WritesWhatTheReaderReads) {
    Volume v;
    v.dims = {5, 4, 3};
    v.spacing = {0.5, 1.5, 2.0};
    v.type = ScalarType::u8;
    for (std::size_t i = 0; i < 60; ++i) v.data.push_back(static_cast<std::byte>(i * 3));
    const auto dir = test::scratch_dir();
    for (const char* name : {"t.nii", "t.nii.gz"}) {
        io::write_nifti(dir / name, v);
        const Volume back = io::read_volume(dir / name);
        EXPECT_EQ(back.dims, v.dims) << name;
        EXPECT_EQ(back.type, ScalarType::u8) << name;
        EXPECT_EQ(back.data, v.data) << name;
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(back.spacing[k], v.spacing[k], 1e-6) << name;
    }
}

TEST(RuleTemplate, FuzzSeedIsValid) {
    // tests/corpus/rules/tiny.rules: what fuzz_rules starts from must parse.
    const RuleTemplate t = load_rule_template(std::filesystem::path(VISTF_SOURCE_DIR) / "tests/corpus/rules/tiny.rules");
    EXPECT_EQ(t.rules.size(), 2u);
    EXPECT_EQ(t.space().groups(), 8);
}

TEST(RuleTemplate, RefusesWhatTheFuzzerFound) {
    // tests/corpus/rules/huge_window.rules: a window side far beyond int (found by fuzz_rules).
    EXPECT_THROW(load_rule_template(std::filesystem::path(VISTF_SOURCE_DIR) / "tests/corpus/rules/huge_window.rules"), InputError);
}

// A label volume's target (one label, or every non-zero voxel) and the slice through its
// middle along an axis, as `rules learn` and `rules apply` take them.
TEST(SliceLabels, TargetOfALabelVolumeAndItsMiddleSlice) {
    Volume mask;
    mask.dims = {4, 3, 5};
    mask.type = ScalarType::u8;
    mask.data.assign(mask.voxel_count(), std::byte{0});
    for (std::size_t z = 1; z <= 3; ++z) mask.data[mask.index(1, 1, z)] = std::byte{z == 2 ? std::uint8_t{7} : std::uint8_t{3}};
    const auto any = target_of(mask, std::nullopt), seven = target_of(mask, 7.0);
    EXPECT_EQ(std::count(any.begin(), any.end(), 1), 3);
    EXPECT_EQ(std::count(seven.begin(), seven.end(), 1), 1);
    EXPECT_EQ(seven[mask.index(1, 1, 2)], 1);
    EXPECT_EQ(middle_slice_of(any, mask.dims, 2), 2u);   // z 1..3
    EXPECT_EQ(middle_slice_of(any, mask.dims, 0), 1u);   // x 1 only
    EXPECT_EQ(middle_slice_of(std::vector<std::uint8_t>(mask.voxel_count(), 0), mask.dims, 2), 2u) << "no target: the grid's middle";
    EXPECT_EQ(slices_through_target(any, mask.dims, 2, "m"), (std::vector<std::size_t>{2, 3}));  // 25%, 50%, 75% of 1..3, rounded
}

// The refinement's searches grow one mask instead of labelling each candidate afresh: after
// every addition, the component they track is the one pick_component chooses.
TEST(Refinement, GrowingComponentsChooseAsPickComponentDoes) {
    const std::array<std::size_t, 3> dims{9, 7, 5};
    const std::size_t n = dims[0] * dims[1] * dims[2];
    for (const bool with_target : {true, false}) {
        std::mt19937 rng(with_target ? 3 : 4);
        std::vector<std::uint8_t> target(with_target ? n : 0), where(n, 0);
        for (auto& t : target) t = rng() % 3 == 0;
        for (std::size_t i = 0; i < n; ++i) where[i] = (i / (dims[0] * dims[1])) % 2 == 0;
        std::vector<std::uint32_t> order(n);
        std::iota(order.begin(), order.end(), 0u);
        std::shuffle(order.begin(), order.end(), rng);
        GrowingComponents grown(dims, target, where);
        std::vector<std::uint8_t> mask(n, 0);
        for (std::size_t k = 0; k < n / 2; ++k) {
            mask[order[k]] = 1;
            grown.add(order[k]);
            const auto picked = pick_component(mask, dims, target);
            std::uint32_t size = 0, overlap = 0, on_slices = 0;
            for (std::size_t i = 0; i < n; ++i)
                if (picked[i]) {
                    ++size;
                    overlap += with_target && target[i];
                    on_slices += where[i];
                }
            const auto b = grown.best();
            ASSERT_EQ(b.size, size) << "after " << k + 1 << " voxels";
            ASSERT_EQ(b.overlap, overlap) << "after " << k + 1 << " voxels";
            ASSERT_EQ(b.on_slices, on_slices) << "after " << k + 1 << " voxels";
        }
    }
}
