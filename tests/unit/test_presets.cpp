// Presets fitted to the volume (issue 15): CT presets in Hounsfield units on HU data, in
// fractions of the range on other data; MR presets at percentiles of the foreground.
#include <gtest/gtest.h>

#include "engine/tf/presets.hpp"
#include "engine/util/errors.hpp"
#include "engine/volume/volume_stats.hpp"
#include "tests/support/phantoms.hpp"

using namespace vistf;

namespace {

// A CT-like block: air (-1000) around a body of soft tissue (40) with a bone core (1000).
Volume hu_phantom() {
    return test::make_phantom({24, 24, 24}, ScalarType::i16, [](double x, double y, double z) {
        const double r = test::radius_from_centre({24, 24, 24}, x, y, z);
        return r < 4 ? 1000.0 : r < 10 ? 40.0 : -1000.0;
    });
}

// Opacity of the bin holding `value` (and gradient fraction g of a 2-D TF).
float alpha_at(const TransferFunction& tf, double value, double g = 0.01) {
    const auto d = *tf.intensity_domain;
    const auto i = static_cast<std::uint32_t>(std::clamp((value - d[0]) / (d[1] - d[0]) * tf.intensity_bins, 0.0, tf.intensity_bins - 1.0));
    const auto j = static_cast<std::uint32_t>(std::clamp(g * tf.gradient_bins, 0.0, tf.gradient_bins - 1.0));
    return tf.at(i, j)[3];
}

}  // namespace

TEST(Presets, EveryPresetParsesAndFitsAnyVolume) {
    const Volume hu = hu_phantom(), ramp = test::ramp_phantom();
    ASSERT_GE(preset_names().size(), 6u);
    for (const auto& name : preset_names()) {
        SCOPED_TRACE(name);
        ASSERT_TRUE(find_preset(name));
        for (const Volume* v : {&hu, &ramp}) {
            const auto tf = fit_preset(name, *v);
            ASSERT_TRUE(tf);
            EXPECT_TRUE(tf->provenance["fit"].contains("units"));
            EXPECT_FALSE(tf->provenance["fit"]["reason"].get<std::string>().empty());
        }
    }
    EXPECT_FALSE(fit_preset("ct-nothing", hu));
}

TEST(Presets, HounsfieldUnitsAreRecognisedByAirAndBoneOrByModality) {
    Volume hu = hu_phantom();
    EXPECT_TRUE(looks_like_hounsfield(hu, value_range(hu)));
    const Volume u8 = test::ramp_phantom();
    EXPECT_FALSE(looks_like_hounsfield(u8, value_range(u8)));
    Volume mr = test::make_phantom({8, 8, 8}, ScalarType::i16, [](double x, double, double) { return x * 400; });  // 0..2800
    EXPECT_FALSE(looks_like_hounsfield(mr, value_range(mr)));
    mr.modality = "CT";
    EXPECT_TRUE(looks_like_hounsfield(mr, value_range(mr)));
}

TEST(Presets, CtPresetsReadHounsfieldUnitsOnHuData) {
    const Volume v = hu_phantom();
    const TransferFunction bone = *fit_preset("ct-bone", v);
    EXPECT_EQ(bone.provenance["fit"]["units"], "hounsfield");
    EXPECT_GT(alpha_at(bone, 1000), 0.7f);
    EXPECT_EQ(alpha_at(bone, 40), 0.0f);
    EXPECT_EQ(alpha_at(bone, -1000), 0.0f);
    const TransferFunction soft = *fit_preset("ct-soft-tissue", v);
    EXPECT_GT(alpha_at(soft, 40), 0.0f);
    EXPECT_GT(alpha_at(soft, 1000), alpha_at(soft, 40));
    EXPECT_EQ(alpha_at(soft, -1000), 0.0f);
    const TransferFunction lung = *fit_preset("ct-lung", v);
    ASSERT_TRUE(lung.is_2d());
    EXPECT_GT(alpha_at(lung, -800, 0.01), 0.0f);   // parenchyma
    EXPECT_EQ(alpha_at(lung, -800, 0.5), 0.0f);    // the same values at the skin's steep edge
    EXPECT_EQ(alpha_at(lung, 40), 0.0f);
    EXPECT_EQ(alpha_at(lung, -1010), 0.0f);
    const TransferFunction vessels = *fit_preset("ct-vessels", v);
    EXPECT_GT(alpha_at(vessels, 300), 0.3f);
    EXPECT_EQ(alpha_at(vessels, 40), 0.0f);
    EXPECT_GT(vessels.at(static_cast<std::uint32_t>((300 + 1024) / 4095.0 * 256), 0)[0], vessels.at(static_cast<std::uint32_t>((300 + 1024) / 4095.0 * 256), 0)[2]);  // red
}

TEST(Presets, CtPresetsUseFractionsOfTheRangeOnOtherDataUnlessForced) {
    const Volume u8 = test::ramp_phantom();
    const TransferFunction range = *fit_preset("ct-bone", u8);
    EXPECT_EQ(range.provenance["fit"]["units"], "range");
    EXPECT_FALSE(range.intensity_domain);  // "auto": the value range, as the files' own form
    EXPECT_EQ(range.rgba, find_preset("ct-bone")->rgba);
    const TransferFunction forced = *fit_preset("ct-bone", u8, TfUnits::hounsfield);
    EXPECT_EQ(forced.provenance["fit"]["units"], "hounsfield");
    EXPECT_EQ((*forced.intensity_domain)[0], -1024);
    const TransferFunction off = *fit_preset("ct-bone", hu_phantom(), TfUnits::range);
    EXPECT_EQ(off.provenance["fit"]["units"], "range");
    EXPECT_THROW(parse_tf_units("kelvin"), UsageError);
    EXPECT_EQ(parse_tf_units("hu"), TfUnits::hounsfield);
}

TEST(Presets, MrPresetsSitAtPercentilesOfTheForeground) {
    // Background 0 (half the voxels), foreground uniform over 100..199 along x.
    const Volume v = test::make_phantom({200, 4, 4}, ScalarType::i16, [](double x, double, double) { return x < 100 ? 0.0 : x; });
    const Foreground fg = foreground_percentiles(v, {5, 50, 99});
    EXPECT_GT(fg.threshold, 0);
    EXPECT_LE(fg.threshold, 100);
    EXPECT_EQ(fg.voxels, 100u * 16);
    EXPECT_NEAR(fg.percentiles[0], 105, 1.5);
    EXPECT_NEAR(fg.percentiles[1], 150, 1.5);
    EXPECT_NEAR(fg.percentiles[2], 199, 1.5);
    const TransferFunction brain = *fit_preset("mr-brain", v);
    EXPECT_EQ(brain.provenance["fit"]["units"], "foreground_percentiles");
    EXPECT_NEAR((*brain.intensity_domain)[0], 105, 1.5);
    EXPECT_NEAR((*brain.intensity_domain)[1], 199, 1.5);
}
