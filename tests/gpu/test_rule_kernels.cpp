// The rule-enhanced TF's shaders against their C++ references: the attributes
// (shaders/rule_attributes.comp, relative 1e-4) and the local frequency distributions
// (shaders/local_frequency.comp: signatures and rule counts, exactly), whole and in z-slabs.
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "compute/preprocess/background.hpp"
#include "compute/rules/attributes.hpp"
#include "compute/rules/local_frequency.hpp"
#include "compute/rules/rules.hpp"
#include "engine/io/volume_reader.hpp"
#include "tests/support/gpu_env.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/phantoms.hpp"

using namespace vistf;
using vistf::test::GpuTest;

namespace {

// Layers of different thickness and value with noise, on anisotropic voxels.
Volume layered(std::array<std::size_t, 3> dims, std::uint32_t seed) {
    return test::noisy_f32_phantom(dims, seed, 15, [](double, double, double, double r) { return r < 5 ? 300.0f : r < 9 ? 800.0f : r < 10 ? 200.0f : 0.0f; });
}

double worst_relative(const AttributeVolume& a, const AttributeVolume& b, int& column) {
    double worst = 0;
    for (int c = 0; c < a.columns; ++c) {
        double scale = 1e-30, diff = 0;
        for (std::size_t i = 0; i < a.values.size() / a.columns; ++i) {
            scale = std::max(scale, std::fabs(static_cast<double>(b.values[i * b.columns + c])));
            diff = std::max(diff, std::fabs(static_cast<double>(a.values[i * a.columns + c]) - b.values[i * b.columns + c]));
        }
        if (diff / scale > worst) {
            worst = diff / scale;
            column = c;
        }
    }
    return worst;
}

gpu::Context capped_context(std::uint64_t bytes) {
    gpu::ContextOptions o = gpu::with_environment({});
    o.validation = true;
    o.max_allocation_bytes = bytes;
    return gpu::Context(o);
}

// Records the reports; cancels once `cancel_after` of them came in (-1: never).
struct SlabRecorder : Progress {
    mutable std::vector<std::pair<std::string, double>> reports;
    int cancel_after = -1;
    void report(std::string_view stage, double fraction) const override { reports.emplace_back(std::string(stage), fraction); }
    bool cancelled() const override { return cancel_after >= 0 && static_cast<int>(reports.size()) >= cancel_after; }
};

std::vector<std::uint32_t> random_bins(std::size_t n, int attributes, int bins, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::vector<std::uint32_t> out(n);
    for (auto& b : out) {
        b = 0;
        for (int a = 0; a < attributes; ++a) b |= static_cast<std::uint32_t>(rng() % bins) << (8 * a);
    }
    return out;
}

}  // namespace

TEST_F(GpuTest, RuleAttributesMatchReference) {
    const Volume v = layered({23, 21, 19}, 3);
    const std::vector<float> values = voxel_values(v);
    AttributeParams p;
    // The size only where the mask says, as the pipelines ask for it.
    std::vector<std::uint8_t> where(values.size());
    for (std::size_t i = 0; i < where.size(); ++i) where[i] = i % 3 != 0;
    const AttributeVolume cpu = rule_attributes_reference(v, values, p, &where);
    int column = -1;
    EXPECT_LT(worst_relative(rule_attributes_gpu(ctx(), v, values, p, Progress::none(), &where), cpu, column), 1e-4) << "attribute " << column;
    for (std::size_t i = 0; i < where.size(); ++i) {
        if (!where[i]) {
            ASSERT_EQ(cpu.values[i * 4 + 3], 0.0f) << "size outside the mask";
        }
    }
    // A subset in another order, and a slab of 2 slices per dispatch.
    p.attributes = {RuleAttribute::size, RuleAttribute::intensity};
    p.std_window = {3, 5, 1};
    p.size_steps = 4;
    const AttributeVolume sub = rule_attributes_reference(v, values, p);
    EXPECT_LT(worst_relative(rule_attributes_gpu(ctx(), v, values, p), sub, column), 1e-4) << "subset, attribute " << column;
    const gpu::Context small = capped_context(2 * 4 * 23 * 21 * (2 * 4 + 1));
    EXPECT_LT(worst_relative(rule_attributes_gpu(small, v, values, p), sub, column), 1e-4) << "slabs, attribute " << column;
    EXPECT_TRUE(small.validation_messages().empty());
}

TEST_F(GpuTest, RuleAttributesReportEachSlabAndStopWhenCancelled) {
    const Volume v = layered({23, 21, 19}, 3);
    const std::vector<float> values = voxel_values(v);
    AttributeParams p;
    p.attributes = {RuleAttribute::intensity, RuleAttribute::std_dev};  // halo 1, 8 bytes out per voxel
    // Half the cap holds 5 slices of input or 2.5 of output: slabs of 2 slices, z0 = 0, 2, .. 18.
    const gpu::Context small = capped_context(2 * 4 * 23 * 21 * 5);
    SlabRecorder rec;
    rule_attributes_gpu(small, v, values, p, rec);
    ASSERT_EQ(rec.reports.size(), 11u);
    for (std::size_t k = 0; k < 10; ++k) {
        EXPECT_EQ(rec.reports[k].first, "attributes");
        EXPECT_DOUBLE_EQ(rec.reports[k].second, 2.0 * static_cast<double>(k) / 19.0) << "slab " << k;
    }
    EXPECT_EQ(rec.reports.back(), std::make_pair(std::string("attributes"), 1.0));
    // Cancelled before the fourth slab: it says which work stopped, and reports no more.
    SlabRecorder cancel;
    cancel.cancel_after = 3;
    try {
        rule_attributes_gpu(small, v, values, p, cancel);
        ADD_FAILURE() << "not cancelled";
    } catch (const Cancelled& e) {
        EXPECT_NE(std::string(e.what()).find("rule attributes"), std::string::npos) << e.what();
    }
    EXPECT_EQ(cancel.reports.size(), 3u);
    EXPECT_TRUE(small.validation_messages().empty());
}

TEST_F(GpuTest, RuleAttributesHaveTheirDefinedValues) {
    // A 5-voxel thick slab of 100 in 0 on unit voxels: its size is 5 mm (the chord along z),
    // its std at the centre of the 5x5x3 window inside the slab is 0.
    Volume v;
    v.dims = {16, 16, 16};
    v.type = ScalarType::u8;
    v.data.assign(v.voxel_count(), std::byte{0});
    for (std::size_t z = 6; z < 11; ++z)
        for (std::size_t i = 0; i < 256; ++i) v.data[z * 256 + i] = std::byte{100};
    const std::vector<float> values = voxel_values(v);
    AttributeParams p;
    const AttributeVolume a = rule_attributes_gpu(ctx(), v, values, p);
    const std::size_t centre = v.index(8, 8, 8);
    EXPECT_FLOAT_EQ(a.values[centre * 4 + 0], 100.0f);
    EXPECT_FLOAT_EQ(a.values[centre * 4 + 1], 0.0f);
    EXPECT_FLOAT_EQ(a.values[centre * 4 + 2], 0.0f);
    EXPECT_FLOAT_EQ(a.values[centre * 4 + 3], 5.0f);
    // On the slab's face the gradient is (100 - 0) / 2 mm and the std is that of 2 of 3 layers.
    const std::size_t face = v.index(8, 8, 6);
    EXPECT_FLOAT_EQ(a.values[face * 4 + 1], 50.0f);
    EXPECT_NEAR(a.values[face * 4 + 2], 100.0 * std::sqrt(2.0) / 3.0, 1e-3);
    // Scaling: the size's range is the longest possible chord, 21 voxels of 1 mm.
    const auto scales = fit_attribute_scales(v, a, p, {});
    EXPECT_DOUBLE_EQ(scales[3].hi, 21.0);
    const auto bins = attribute_bins(a, scales, 10);
    EXPECT_EQ((bins[centre] >> 24) & 255u, 2u);  // 5 / 21 = 0.238
    EXPECT_EQ(bins[centre] & 255u, 9u);          // the maximum intensity falls in the last bin
}

TEST_F(GpuTest, LocalFrequencyKernelsEqualReferences) {
    const std::array<std::size_t, 3> dims{29, 17, 13};
    const auto bins = random_bins(dims[0] * dims[1] * dims[2], 3, 7, 5);
    const BinnedVolume v{dims, 3, &bins};
    std::vector<std::uint32_t> voxels;
    for (std::uint32_t i = 0; i < bins.size(); i += 5) voxels.push_back(i);
    std::mt19937 rng(9);
    for (const auto& [window, depth, axis] : {std::tuple{11, 1, 2}, std::tuple{5, 3, 0}, std::tuple{3, 5, 1}}) {
        FrequencyParams p;
        p.value_bins = 7;
        p.frequency_bins = 9;
        p.window = window;
        p.depth = depth;
        p.axis = axis;
        const Signatures cpu = local_signatures_reference(v, voxels, p);
        const Signatures gpu = local_signatures_gpu(ctx(), v, voxels, p);
        ASSERT_EQ(gpu.groups, 21);
        EXPECT_EQ(gpu.intervals, cpu.intervals) << "signatures, window " << window << "x" << depth << " axis " << axis;
        std::vector<std::uint32_t> masks(21);
        for (auto& m : masks) m = rng() & ((1u << 9) - 1);
        std::vector<std::uint8_t> where(bins.size());
        for (std::size_t i = 0; i < where.size(); ++i) where[i] = (i / 7) % 2;
        const auto counts = rule_counts_reference(v, masks, p, &where);
        EXPECT_EQ(rule_counts_gpu(ctx(), v, masks, p, Progress::none(), &where), counts) << "rule counts, window " << window;
        // Counts agree with the signatures: n_fs = the rules a signature satisfies.
        RuleSpace space{{RuleAttribute::intensity, RuleAttribute::gradient, RuleAttribute::std_dev}, 7, 9};
        std::vector<Rule> rules;
        for (int g = 0; g < 21; ++g)
            for (int f = 0; f < 9; ++f)
                if (masks[g] >> f & 1u) rules.push_back(Rule{g / 7, g % 7, f});
        for (std::size_t r = 0; r < voxels.size(); ++r) {
            if (where[voxels[r]]) {
                ASSERT_EQ(counts[voxels[r]], satisfied_rules(space, cpu.row(r), rules)) << "voxel " << voxels[r];
            }
        }
        // Slabs of a few slices give the same.
        const gpu::Context small = capped_context(2 * 4 * 29 * 17 * 7);
        EXPECT_EQ(local_signatures_gpu(small, v, voxels, p).intervals, cpu.intervals) << "slabs";
        EXPECT_EQ(rule_counts_gpu(small, v, masks, p, Progress::none(), &where), counts) << "slabs";
        EXPECT_TRUE(small.validation_messages().empty());
    }
}

TEST_F(GpuTest, LocalFrequencyIntervalsAreTheDefinedFractions) {
    // One attribute, two bins: the left half of x is bin 0. A voxel at x = 8 with an 11 x 11 window
    // sees x 3..13: 5 of 11 columns in bin 0 -> 45% -> interval 4 of 10; bin 1: 55% -> 5.
    const std::array<std::size_t, 3> dims{16, 16, 3};
    std::vector<std::uint32_t> bins(16 * 16 * 3);
    for (std::size_t i = 0; i < bins.size(); ++i) bins[i] = (i % 16) < 8 ? 0u : 1u;
    const BinnedVolume v{dims, 1, &bins};
    FrequencyParams p;
    p.value_bins = 2;
    const std::vector<std::uint32_t> voxel{static_cast<std::uint32_t>(8 + 16 * (8 + 16 * 1))};
    const Signatures s = local_signatures_gpu(ctx(), v, voxel, p);
    EXPECT_EQ(s.row(0)[0], 4);
    EXPECT_EQ(s.row(0)[1], 5);
}

TEST_F(GpuTest, RuleKernelsMatchReferencesOnRealVolume) {
    const auto path = test::shared_data("ct/tooth.nrrd");
    VISTF_REQUIRE_SHARED(path);
    Volume v = io::read_volume(path);
    // Its middle 24 slices: the references' cost under the sanitizers, with the real texture kept.
    const std::size_t slice = v.dims[0] * v.dims[1] * scalar_size(v.type), z0 = v.dims[2] / 2 - 12;
    v.data = std::vector<std::byte>(v.data.begin() + static_cast<std::ptrdiff_t>(z0 * slice), v.data.begin() + static_cast<std::ptrdiff_t>((z0 + 24) * slice));
    v.dims[2] = 24;
    const std::vector<float> values = voxel_values(v);
    AttributeParams p;
    p.size_steps = 4;  // the reference's cost; the kernel's march is the same at any length
    const AttributeVolume cpu = rule_attributes_reference(v, values, p);
    int column = -1;
    EXPECT_LT(worst_relative(rule_attributes_gpu(ctx(), v, values, p), cpu, column), 1e-4) << "attribute " << column;
    const auto bins = attribute_bins(cpu, fit_attribute_scales(v, cpu, p, {}), 10);
    const BinnedVolume bv{v.dims, 4, &bins};
    FrequencyParams fp;
    std::vector<std::uint32_t> masks(40);
    for (std::size_t g = 0; g < masks.size(); ++g) masks[g] = (0x2a5u >> (g % 3)) & 0x3ffu;
    EXPECT_EQ(rule_counts_gpu(ctx(), bv, masks, fp), rule_counts_reference(bv, masks, fp));
}
