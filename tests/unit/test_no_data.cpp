// Voxels without data (NaN, +-inf; engine/volume/no_data.hpp): read, counted, and left out of
// the range, statistics, gradients of their neighbours, the IGM histogram and the background.
#include <cmath>

#include <gtest/gtest.h>

#include "compute/preprocess/background.hpp"
#include "compute/histogram/igm_histogram.hpp"
#include "engine/io/volume_reader.hpp"
#include "engine/render/render_inputs.hpp"
#include "engine/volume/no_data.hpp"
#include "engine/volume/volume_stats.hpp"
#include "tests/support/no_data_phantom.hpp"
#include "tests/support/paths.hpp"

using namespace vistf;

namespace {

// tests/corpus/make_corpus.py: value x + 10y + 100z on 4 x 3 x 2, NaN at 0 and 13, +inf at 5, -inf at 23.
constexpr std::size_t kNan[] = {0, 13}, kInf[] = {5, 23};

bool is_hole(std::size_t i) { return i == kNan[0] || i == kNan[1] || i == kInf[0] || i == kInf[1]; }

}  // namespace

TEST(NoData, NanAndInfiniteVoxelsAreReadCountedAndKept) {
    for (const char* name : {"nodata/nan_inf.nii", "nodata/nan_inf_be.nrrd"}) {
        const Volume v = io::read_volume(test::corpus(name));
        ASSERT_EQ(v.dims, (std::array<std::size_t, 3>{4, 3, 2})) << name;
        EXPECT_EQ(count_no_data(v), 4u) << name;
        ASSERT_FALSE(v.warnings.empty()) << name;
        EXPECT_NE(v.warnings.back().find("4 voxels are NaN or infinite: treated as no data"), std::string::npos) << v.warnings.back();
        double sum = 0, n = 0;
        for (std::size_t i = 0; i < v.voxel_count(); ++i) {
            const std::size_t x = i % 4, y = i / 4 % 3, z = i / 12;
            if (is_hole(i)) {
                EXPECT_FALSE(std::isfinite(v.value(i))) << name << " voxel " << i;
            } else {
                EXPECT_EQ(v.value(i), static_cast<double>(x + 10 * y + 100 * z)) << name << " voxel " << i << ": finite values are never altered";
                sum += v.value(i);
                n += 1;
            }
        }
        const ValueRange r = value_range(v);
        EXPECT_EQ(r.min, 1.0) << name;    // voxel 0 is NaN
        EXPECT_EQ(r.max, 122.0) << name;  // voxel 23 (123) is -inf
        const VolumeStats s = compute_stats(v);
        EXPECT_NEAR(s.mean, sum / n, 1e-9) << name;
        std::uint64_t counted = 0;
        for (const auto c : s.histogram) counted += c;
        EXPECT_EQ(counted, v.voxel_count() - 4) << name;
        const std::vector<std::uint8_t> mask = no_data_mask(v);
        for (std::size_t i = 0; i < mask.size(); ++i) EXPECT_EQ(mask[i] != 0, is_hole(i)) << i;
    }
}

TEST(NoData, FillReadsTheFiniteNeighboursMean) {
    const Volume v = test::float_ramp_with_holes({5, 5, 5}, [](std::size_t x, std::size_t y, std::size_t z) { return x == 2 && y == 2 && z == 2; });
    const std::vector<float> f = filled_values(v, no_data_mask(v));
    // The 26 neighbours of a linear ramp average to its value at the centre.
    EXPECT_FLOAT_EQ(f[v.index(2, 2, 2)], 100.0f + 4 + 2);
    EXPECT_FLOAT_EQ(f[v.index(1, 2, 2)], v.value(v.index(1, 2, 2)));
    // Far from any data: the finite minimum.
    const Volume w = test::float_ramp_with_holes({6, 4, 4}, [](std::size_t x, std::size_t, std::size_t) { return x < 3; });
    const std::vector<float> g = filled_values(w, no_data_mask(w));
    EXPECT_FLOAT_EQ(g[w.index(0, 1, 1)], static_cast<float>(value_range(w).min));
}

TEST(NoData, HolesDoNotPoisonTheGradientsOfTheirNeighbours) {
    // On a linear ramp, one-sided differences are exact: every voxel with data keeps the
    // gradient it has without the holes, and the robust maximum is unchanged.
    const std::array<std::size_t, 3> d{12, 10, 8};
    const Volume full = test::float_ramp_with_holes(d, [](std::size_t, std::size_t, std::size_t) { return false; });
    // No two holes face each other across a voxel, and none lies next to the border, so every
    // voxel with data keeps a neighbour on at least one side along each axis.
    const Volume holed = test::float_ramp_with_holes(d, [d](std::size_t x, std::size_t y, std::size_t z) {
        return (x + 2 * y + 3 * z) % 7 == 0 && x >= 2 && y >= 2 && z >= 2 && x + 2 < d[0] && y + 2 < d[1] && z + 2 < d[2];
    });
    const VolumeRenderData a = prepare_volume(full), b = prepare_volume(holed);
    EXPECT_EQ(a.no_data_voxels, 0u);
    EXPECT_GT(b.no_data_voxels, 20u);
    EXPECT_DOUBLE_EQ(a.gradient_max, b.gradient_max);
    for (std::size_t i = 0; i < full.voxel_count(); ++i) {
        if (b.no_data[i]) {
            EXPECT_EQ(b.gradient[4 * i + 3], 0) << "a voxel without data has no gradient";
            continue;
        }
        for (int c = 0; c < 4; ++c) ASSERT_EQ(a.gradient[4 * i + c], b.gradient[4 * i + c]) << "voxel " << i << " channel " << c;
    }
}

TEST(NoData, TheIgmHistogramCountsOnlyTheVoxelsWithData) {
    // The same ramp with and without holes (the holes inside the range): every finite voxel has
    // the same level and gradient, so the histogram loses exactly the holes' bins.
    const std::array<std::size_t, 3> d{16, 9, 7};
    auto hole = [d](std::size_t x, std::size_t y, std::size_t z) {
        return (x * 3 + y + z) % 5 == 0 && x >= 2 && y >= 2 && z >= 2 && x + 2 < d[0] && y + 2 < d[1] && z + 2 < d[2];
    };
    const Volume full = test::float_ramp_with_holes(d, [](std::size_t, std::size_t, std::size_t) { return false; });
    const Volume holed = test::float_ramp_with_holes(d, hole);
    const VolumeRenderData a = prepare_volume(full), b = prepare_volume(holed);
    const IgmHistogram ha = igm_histogram_reference(a, 32, 8), hb = igm_histogram_reference(b, 32, 8);
    const IgmHistogram holes_only = [&] {
        VolumeRenderData only = a;
        only.no_data.assign(full.voxel_count(), 1);
        for (std::size_t i = 0; i < full.voxel_count(); ++i) only.no_data[i] = !b.no_data[i];
        return igm_histogram_reference(only, 32, 8);
    }();
    double total = 0;
    for (std::size_t k = 0; k < ha.counts.size(); ++k) {
        EXPECT_EQ(hb.counts[k], ha.counts[k] - holes_only.counts[k]) << "bin " << k;
        total += hb.counts[k];
    }
    EXPECT_EQ(total, static_cast<double>(full.voxel_count() - b.no_data_voxels));
}

TEST(NoData, VoxelsWithoutDataAreBackground) {
    const Volume v = test::masked_sphere({20, 18, 16});
    const std::vector<float> values = voxel_values(v);
    for (const float f : values) ASSERT_TRUE(std::isfinite(f));
    const std::size_t holes = count_no_data(v);
    BackgroundParams none;
    none.enabled = false;
    const Background off = remove_background(v, values, none);
    EXPECT_EQ(off.background_voxels, holes) << "no data is background even without background removal";
    const Background otsu = remove_background(v, values, {});
    const std::vector<std::uint8_t> mask = no_data_mask(v);
    for (std::size_t i = 0; i < mask.size(); ++i)
        if (mask[i]) {
            ASSERT_EQ(otsu.mask[i], 1) << i;
        }
    EXPECT_GE(otsu.background_voxels, holes);
    EXPECT_GT(otsu.foreground_voxels, 0u);
}
