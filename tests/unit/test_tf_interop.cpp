// Other tools' TF files: Slicer's own .vp and 31 presets read, every number kept through
// write and read, bad files named with their line or field, and the fits the exporter uses.
#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "compute/interop/separable_fit.hpp"
#include "engine/io/bytes.hpp"
#include "engine/render/render_inputs.hpp"
#include "engine/tf/interop/foreign_tf.hpp"
#include "engine/tf/interop/niivue_colormap.hpp"
#include "engine/tf/interop/paraview_preset.hpp"
#include "engine/tf/interop/slicer_files.hpp"
#include "engine/util/errors.hpp"
#include "tests/support/paths.hpp"

namespace vistf {
namespace {

std::string text_of(const std::filesystem::path& p) {
    const io::Bytes b = io::read_file(p);
    return std::string(io::as_text(b));
}

// Every number a file holds; `all` adds the midpoints, the sharpness and the effective
// range, which a .vp has no place for.
std::vector<double> numbers_of(const SeparableTf& s, bool all = false) {
    std::vector<double> v{double(s.interpolation), double(s.shade), s.ambient, s.diffuse, s.specular, s.specular_power, s.opacity_unit_mm.value_or(-1)};
    if (all) v.insert(v.end(), s.effective_range.begin(), s.effective_range.end());
    for (const auto* fn : {&s.scalar_opacity, &s.gradient_opacity})
        for (const auto& p : *fn) {
            v.insert(v.end(), {p.x, p.y});
            if (all) v.insert(v.end(), {p.midpoint, p.sharpness});
        }
    for (const auto& p : s.color) {
        v.insert(v.end(), {p.x, p.rgb[0], p.rgb[1], p.rgb[2]});
        if (all) v.insert(v.end(), {p.midpoint, p.sharpness});
    }
    return v;
}

void expect_same_numbers(const SeparableTf& a, const SeparableTf& b, const std::string& what, bool all = false) {
    const auto x = numbers_of(a, all), y = numbers_of(b, all);
    ASSERT_EQ(x.size(), y.size()) << what;
    for (std::size_t k = 0; k < x.size(); ++k) EXPECT_NEAR(x[k], y[k], 1e-6 * std::max(1.0, std::abs(x[k]))) << what << " number " << k;
}

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no InputError)";
}

TEST(TfInterop, ReadsSlicersOwnVpFile) {
    const auto path = test::shared_interop("slicer_VolumeProperty.vp");
    VISTF_REQUIRE_SHARED(path);
    const SeparableTf s = parse_slicer_vp(text_of(path), path.string());
    ASSERT_EQ(s.scalar_opacity.size(), 4u);  // "8 -17 0 13 0 103 1 235 1": four (x, opacity) points
    EXPECT_EQ(s.scalar_opacity[2].x, 103);
    EXPECT_EQ(s.scalar_opacity[2].y, 1);
    ASSERT_EQ(s.gradient_opacity.size(), 2u);
    EXPECT_EQ(s.color.size(), 7u);
    EXPECT_EQ(s.interpolation, 1);
    EXPECT_TRUE(s.shade);
    EXPECT_DOUBLE_EQ(s.diffuse, 0.42);
    EXPECT_DOUBLE_EQ(s.ambient, 0.44);
    EXPECT_DOUBLE_EQ(s.specular, 0.46);
    EXPECT_DOUBLE_EQ(s.specular_power, 38.5);
    expect_same_numbers(s, parse_slicer_vp(write_slicer_vp(s), "written"), "the .vp written again");
}

TEST(TfInterop, ReadsAll31SlicerPresetsAndKeepsEveryNumberThroughEachFormat) {
    const auto path = test::shared_interop("slicer_presets.xml");
    VISTF_REQUIRE_SHARED(path);
    const auto presets = parse_slicer_presets(text_of(path), path.string());
    ASSERT_EQ(presets.size(), 31u);
    EXPECT_EQ(presets.front().name, "CT-AAA");
    EXPECT_EQ(presets.back().name, "uCT-Skull");
    for (const auto& p : presets) {
        expect_same_numbers(p, parse_slicer_vp(write_slicer_vp(p), "vp"), p.name + " through .vp");
        expect_same_numbers(p, parse_slicer_vp_json(write_slicer_vp_json(p), "vp.json"), p.name + " through .vp.json", true);
        const SeparableTf xml = parse_slicer_presets("<MRML>" + write_slicer_preset_element(p) + "</MRML>", "xml").at(0);
        expect_same_numbers(p, xml, p.name + " through presets.xml");
        EXPECT_EQ(xml.effective_range, p.effective_range) << p.name;
        EXPECT_EQ(xml.name, p.name);
    }
}

TEST(TfInterop, ASlicerPresetBecomesATfInItsOwnUnits) {
    const auto path = test::shared_interop("slicer_presets.xml");
    VISTF_REQUIRE_SHARED(path);
    const auto tf = load_foreign_tf(path.string() + ":CT-AAA");
    ASSERT_TRUE(tf);
    EXPECT_EQ(tf->intensity_domain, (std::array<double, 2>{-3024, 3071}));  // HU, never rescaled
    EXPECT_EQ(tf->opacity_unit_mm, 1.0);
    EXPECT_EQ(tf->gradient_bins, 1u);  // its gradient opacity is 1 everywhere
    auto alpha_at = [&](double hu) { return tf->rgba[static_cast<std::size_t>((hu + 3024) / 6095 * tf->intensity_bins)][3]; };
    EXPECT_EQ(alpha_at(100), 0);                  // below 143.556 HU
    EXPECT_NEAR(alpha_at(190), 0.69, 0.01);       // between 166.222 (0.686) and 214.389 (0.696)
    EXPECT_NEAR(alpha_at(1000), 0.83, 0.01);      // 419.736 (0.833) .. 3071 (0.804)
    // An unedited import gives back its own functions, so an export writes the same numbers.
    const auto kept = imported_functions(*tf);
    ASSERT_TRUE(kept);
    EXPECT_EQ(kept->format, "slicer-presets");
    EXPECT_EQ(kept->functions.scalar_opacity.size(), 6u);
    TransferFunction edited = *tf;
    edited.rgba[10][3] = 0.5f;
    EXPECT_FALSE(imported_functions(edited));
}

TEST(TfInterop, AGradientOpacityMakesA2dTf) {
    SeparableTf s;
    s.name = "test";
    s.scalar_opacity = {{0, 0}, {100, 1}};
    s.gradient_opacity = {{0, 0}, {50, 1}};
    s.color = {{0, {1, 0, 0}}, {100, {0, 0, 1}}};
    const TransferFunction tf = sample_separable(s);
    ASSERT_TRUE(tf.is_2d());
    EXPECT_EQ(tf.gradient_max, 50.0);
    const std::uint32_t top = tf.intensity_bins - 1;
    EXPECT_NEAR(tf.at(top, tf.gradient_bins - 1)[3], 1.0, 0.02);
    EXPECT_NEAR(tf.at(top, 0)[3], 0.0, 0.02);
    EXPECT_NEAR(tf.at(top, tf.gradient_bins / 2)[3], 0.5, 0.02);
    EXPECT_NEAR(tf.at(0, 0)[0], 1.0, 0.01);  // colour from x alone
}

TEST(TfInterop, ASlicerGradientOpacityIsPerMeanVoxelSpacingUntilItMeetsItsVolume) {
    SeparableTf s;
    s.name = "test";
    s.scalar_opacity = {{0, 1}, {100, 1}};
    s.gradient_opacity = {{0, 0}, {60, 1}};
    s.color = {{0, {1, 1, 1}}, {100, {1, 1, 1}}};
    const TransferFunction tf = sample_separable(s);
    EXPECT_EQ(tf.gradient_unit, TransferFunction::GradientUnit::mean_voxel);
    EXPECT_EQ(tf.gradient_max, 60.0);
    // Kept through a vistf TF file.
    const TransferFunction again = parse_transfer_function(to_json(tf), "again");
    EXPECT_EQ(again.gradient_unit, TransferFunction::GradientUnit::mean_voxel);
    // VTK's 60 per mean spacing is 60 / 2 per mm on a volume of 1 x 2 x 3 mm.
    const TransferFunction mm = gradient_in_mm(again, {1, 2, 3});
    EXPECT_EQ(mm.gradient_unit, TransferFunction::GradientUnit::mm);
    EXPECT_DOUBLE_EQ(*mm.gradient_max, 30.0);
    EXPECT_EQ(gradient_in_mm(mm, {1, 2, 3}).gradient_max, mm.gradient_max);  // once only
    // An import is still "unedited" once converted for its volume.
    TransferFunction imported_tf = tf;
    imported_tf.provenance = {{"imported", {{"format", "slicer-vp"}, {"functions", to_json(s)}}}};
    EXPECT_TRUE(imported_functions(gradient_in_mm(imported_tf, {1, 2, 3}), {1, 2, 3}));
}

TEST(TfInterop, HostileFilesAreRefusedOrBoundedNeverHuge) {
    const std::string tail = "4 0 1 255 1\n8 0 0 0 0 100 1 1 1\n";
    auto vp = [&](const std::string& opacity) { return "1\n1\n0.4\n0.4\n0.4\n10\n" + opacity + "\n" + tail; };
    // Positions that overflow a span, and a niivue window that does.
    EXPECT_NE(error_of([&] { parse_slicer_vp(vp("4 -1e308 0 1e308 1"), "huge.vp"); }).find("beyond +-1e12"), std::string::npos);
    EXPECT_NE(error_of([] { niivue_to_separable(parse_niivue_colormap(R"({"min": -1e308, "max": 1e308, "R": [0, 2], "G": [0, 2], "B": [0, 2], "I": [0, 255]})", "w.json"), "w.json"); })
                  .find("position"),
              std::string::npos);
    // A lone point far out still gets a span.
    SeparableTf one;
    one.scalar_opacity = {{1e11, 0.5}};
    one.color = {{1e11, {1, 1, 1}}};
    const auto tf = sample_separable(one);
    EXPECT_GT(tf.intensity_domain->at(1), tf.intensity_domain->at(0));
    // Close points on both axes: at most 2^20 bins (16 MiB), not 4096 x 1024.
    SeparableTf fine;
    fine.scalar_opacity = {{0, 0}, {1e-3, 1}, {1000, 1}};
    fine.gradient_opacity = {{0, 0}, {1e-3, 1}, {1000, 0.5}};
    fine.color = {{0, {1, 1, 1}}, {1000, {1, 1, 1}}};
    EXPECT_LE(sample_separable(fine).bin_count(), std::size_t{1} << 20);
    // Cubic interpolation (VTK's 2) is written and read back.
    SeparableTf cubic = parse_slicer_vp(vp("4 0 0 100 1"), "c.vp");
    cubic.interpolation = 2;
    EXPECT_EQ(parse_slicer_vp(write_slicer_vp(cubic), "again.vp").interpolation, 2);
    // Provenance edited by hand is no import: the table is what the TF is.
    TransferFunction edited = sample_separable(cubic);
    edited.provenance = {{"imported", {{"format", 7}, {"functions", "x"}}}};
    EXPECT_FALSE(imported_functions(edited));
    edited.provenance = {{"imported", {{"format", "slicer-vp"}, {"functions", {{"name", 1}}}}}};
    EXPECT_FALSE(imported_functions(edited));
}

TEST(TfInterop, BadFilesAreNamedWithTheLineOrField) {
    const std::string good = "1\n1\n0.4\n0.4\n0.4\n10\n4 0 0 100 1\n4 0 1 255 1\n8 0 0 0 0 100 1 1 1\n";
    EXPECT_NO_THROW(parse_slicer_vp(good, "ok.vp"));
    EXPECT_NE(error_of([] { parse_slicer_vp("1\n1\n0.4\n", "short.vp"); }).find("9 lines"), std::string::npos);
    EXPECT_NE(error_of([] { parse_slicer_vp("1\n1\n0.4\n0.4\n0.4\n10\n6 0 0 100 1\n4 0 1 255 1\n8 0 0 0 0 100 1 1 1\n", "count.vp"); })
                  .find("count.vp line 7"),
              std::string::npos);
    EXPECT_NE(error_of([] { parse_slicer_vp("1\n1\n0.4\n0.4\n0.4\n10\n4 0 0 100 x\n4 0 1 255 1\n8 0 0 0 0 100 1 1 1\n", "nan.vp"); }).find("line 7"),
              std::string::npos);
    EXPECT_NE(error_of([] { parse_slicer_vp("1\n1\n0.4\n0.4\n0.4\n10\n4 100 0 0 1\n4 0 1 255 1\n8 0 0 0 0 100 1 1 1\n", "down.vp"); }).find("must not go down"),
              std::string::npos);
    EXPECT_NE(error_of([] { parse_slicer_vp("1\n1\n0.4\n0.4\n0.4\n10\n4 0 0 100 2\n4 0 1 255 1\n8 0 0 0 0 100 1 1 1\n", "big.vp"); }).find("outside [0, 1]"),
              std::string::npos);
    EXPECT_NE(error_of([] { parse_slicer_presets("<MRML>\n<VolumeProperty name=\"A\" scalarOpacity=\"4 0 0 1 1\"/></MRML>", "p.xml"); })
                  .find("p.xml line 2 (A): <VolumeProperty> has no attribute \"colorTransfer\""),
              std::string::npos);
    EXPECT_NE(error_of([] { parse_slicer_presets("<MRML/>", "empty.xml"); }).find("no <VolumeProperty>"), std::string::npos);
    EXPECT_NE(error_of([] { parse_slicer_vp_json(R"({"volumeProperties": [{"components": [{}]}]})", "c.vp.json"); })
                  .find("components[0] has no \"scalarOpacity\""),
              std::string::npos);
    // A ParaView file mixes colour maps and TFs: the colour map alone is refused when chosen.
    const auto presets = test::corpus("tf/paraview_presets.json");
    EXPECT_NO_THROW(load_foreign_tf(presets.string() + ":Test Bone"));
    EXPECT_NE(error_of([&] { load_foreign_tf(presets.string() + ":Colours only"); }).find("\"Colours only\" has no opacity \"Points\""), std::string::npos);
    EXPECT_NE(error_of([&] { load_foreign_tf(presets.string()); }).find("holds 2 presets; name one"), std::string::npos);
    EXPECT_NE(error_of([] { parse_niivue_colormap(R"({"R": [0, 255], "G": [0, 255], "B": [0, 255], "A": [0, 300], "I": [0, 255]})", "nv.json"); })
                  .find("\"A\"[1] must be an integer in 0..255"),
              std::string::npos);
    EXPECT_NE(error_of([] { parse_niivue_colormap(R"({"R": [0, 1, 2], "G": [0, 1, 2], "B": [0, 1, 2], "I": [0, 200, 100]})", "nv.json"); }).find("\"I\""),
              std::string::npos);
    EXPECT_NE(error_of([] { niivue_to_separable(parse_niivue_colormap(R"({"R": [0, 2], "G": [0, 2], "B": [0, 2], "I": [0, 255]})", "w.json"), "w.json"); })
                  .find("no \"min\" and \"max\""),
              std::string::npos);
}

TEST(TfInterop, ReadsNiivuesColormapAsMakeLutFillsIt) {
    const auto path = test::shared_interop("niivue_ct_bones.json");
    VISTF_REQUIRE_SHARED(path);
    const NiivueColormap c = parse_niivue_colormap(text_of(path), path.string());
    const SeparableTf s = niivue_to_separable(c, "ct_bones");
    // I = 128 sits at min + 128 / 255 (max - min), with A = 100.
    EXPECT_NEAR(s.scalar_opacity[2].x, 180 + 128.0 / 255 * 420, 1e-9);
    EXPECT_NEAR(evaluate(s.scalar_opacity, 180 + 128.0 / 255 * 420), 100 / 255.0, 1e-12);
    EXPECT_FALSE(s.opacity_unit_mm);  // niivue's opacities carry no length
    const NiivueColormap again = parse_niivue_colormap(write_niivue_colormap(c), "again");
    EXPECT_EQ(again.a, c.a);
    EXPECT_EQ(again.index, c.index);
    EXPECT_EQ(again.min, c.min);
}

TEST(TfInterop, ParaviewPresetsReadAndWriteByName) {
    SeparableTf s;
    s.name = "mine";
    s.scalar_opacity = {{-1000, 0, 0.3, 0.2}, {400, 0.8, 0.5, 0}};
    s.color = {{-1000, {0, 0, 0}}, {400, {1, 0.9, 0.8}}};
    const auto back = parse_paraview_presets(write_paraview_preset(s), "pv.json");
    ASSERT_EQ(back.size(), 1u);
    EXPECT_EQ(back[0].name, "mine");
    const auto x = numbers_of(s, true), y = numbers_of(back[0], true);
    EXPECT_EQ(x, y);
    // Chosen by name from a file of several; the list says which can be a TF.
    const auto file = test::corpus("tf/paraview_presets.json");
    const auto presets = foreign_presets(file.string());
    ASSERT_EQ(presets.size(), 2u);
    EXPECT_TRUE(presets[0].usable);
    EXPECT_FALSE(presets[1].usable);
    const auto tf = load_foreign_tf(file.string() + ":Test Bone");
    ASSERT_TRUE(tf);
    EXPECT_EQ(tf->provenance["imported"]["name"], "Test Bone");
    EXPECT_EQ(tf->intensity_domain, (std::array<double, 2>{-1000, 700}));
    EXPECT_NE(error_of([&] { load_foreign_tf(file.string() + ":test bone"); }).find("Did you mean \"Test Bone\""), std::string::npos);
}

TEST(TfInterop, SeparableFitRecoversARankOneTableAndThePowerFitItsExponent) {
    OpacityTable t{64, 8, {}, std::vector<double>(64 * 8, 1.0)};
    for (std::uint32_t g = 0; g < 8; ++g)
        for (std::uint32_t i = 0; i < 64; ++i) t.alpha.push_back((i / 63.0) * std::pow((g + 0.5) / 8, 2.0));
    const auto fit = fit_separable(t);
    for (std::uint32_t g = 0; g < 8; ++g)
        for (std::uint32_t i = 0; i < 64; ++i) EXPECT_NEAR(fit.scalar[i] * fit.gradient[g], t.at(i, g), 1e-6);
    EXPECT_DOUBLE_EQ(*std::max_element(fit.gradient.begin(), fit.gradient.end()), 1.0);
    const auto power = fit_gradient_power(t);
    EXPECT_NEAR(power.exponent, 2.0, 1e-9);
    // The 1-D form is the occurrence-weighted mean over the gradient bins: all weight on g = 7.
    std::fill(t.weights.begin(), t.weights.end(), 0.0);
    for (std::uint32_t i = 0; i < 64; ++i) t.weights[i + 64 * 7] = 100;
    const auto one_d = fit_one_d(t);
    EXPECT_NEAR(one_d[63], t.at(63, 7), 1e-3);
}

TEST(TfInterop, AnOpacityPerMillimetreIsCorrectedForTheVoxelSize) {
    TransferFunction tf;
    tf.intensity_bins = 2;
    tf.rgba = {{1, 1, 1, 0.5f}, {1, 1, 1, 0.5f}};
    tf.intensity_domain = std::array<double, 2>{0, 1};
    VolumeRenderData vol;
    vol.spacing = {3, 3, 3};
    vol.range = {0, 1};
    const double step = 0.5;
    // vistf's own: per reference length (3 mm here); a sample of 0.5 of it.
    EXPECT_NEAR(prepare_tf(tf, vol, step).table[3], 1 - std::pow(0.5, 0.5), 1e-6);
    // Slicer's: per 1 mm; a sample is 1.5 mm.
    tf.opacity_unit_mm = 1.0;
    EXPECT_NEAR(prepare_tf(tf, vol, step).table[3], 1 - std::pow(0.5, 1.5), 1e-6);
}

}  // namespace
}  // namespace vistf
