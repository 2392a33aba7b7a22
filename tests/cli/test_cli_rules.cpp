// `vistf rules learn` and `vistf rules apply` from the command line: a phantom end to end
// (reports, images, template reuse, determinism), bad input, and the quality goals on real
// data: the ch2 brain (Debian's mricron-data) and the brain1 tumour of ../shared/data.
#include <cmath>
#include <cstring>
#include <fstream>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/io/bytes.hpp"
#include "engine/io/volume_reader.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/rules_phantom.hpp"
#include "tests/support/run_cli.hpp"

using namespace vistf;
using test::run_vistf;

namespace {

using test::q;

void write_phantom(const std::filesystem::path& dir) { test::write_rules_phantom(dir); }

using test::read_json;

}  // namespace

TEST(CliRules, PhantomEndToEnd) {
    const auto dir = test::scratch_dir();
    write_phantom(dir);
    const std::string volume = q(dir / "p.nhdr"), labels = q(dir / "l.nhdr");
    const auto learn = run_vistf("rules learn " + volume + " --labels " + labels + " --slices 12,19 --attributes int --window 3 -o " +
                                 q(dir / "r.json") + " --report " + q(dir / "lr.json"));
    ASSERT_EQ(learn.code, 0) << learn.err;
    const auto lj = read_json(dir / "lr.json");
    for (const char* f : {"fitness_curve", "best_fitness", "selected_rules", "candidates", "target_samples", "other_samples", "learning_dice"})
        EXPECT_TRUE(lj.contains(f)) << f;
    for (const char* t : {"features", "ga", "total"}) EXPECT_TRUE(lj["timings_s"].contains(t)) << t;
    EXPECT_GT(lj["best_fitness"].get<double>(), 1.7);
    EXPECT_LE(lj["best_fitness"].get<double>(), 2.0);
    EXPECT_EQ(lj["fitness_curve"].size(), lj["generations"].get<std::size_t>() + 1);
    ASSERT_FALSE(lj["selected_rules"].empty());
    EXPECT_NE(lj["selected_rules"][0].get<std::string>().find("> and <Frequency: ["), std::string::npos);
    for (const char* f : {"r.json", "r_slices.png", "r_fitness.png"}) EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;

    // The same seed learns the same rules.
    ASSERT_EQ(run_vistf("rules learn " + volume + " --labels " + labels + " --slices 12,19 --attributes int --window 3 -o " + q(dir / "r2.json") +
                        " --report " + q(dir / "lr2.json")).code, 0);
    EXPECT_EQ(read_json(dir / "lr2.json")["selected_rules"], lj["selected_rules"]);

    // Applied with the labels: Dice over all slices, beside the interval baseline.
    for (const char* mode : {"thesis", "learned"}) {
        const auto out = dir / (std::string(mode) + ".nii.gz");
        const auto apply = run_vistf("rules apply " + volume + " --rules " + q(dir / "r.json") + " --labels " + labels + " --slices 12,19 --refine " + mode +
                                     " -o " + q(out) + " --render " + q(dir / (std::string(mode) + ".png")) + " --size 64x64 --report " + q(dir / "ar.json"));
        ASSERT_EQ(apply.code, 0) << apply.err;
        const auto aj = read_json(dir / "ar.json");
        // A small ball: the window's reach blurs its edge, which the learned refinement undoes.
        EXPECT_GT(aj["dice"].get<double>(), std::string(mode) == "thesis" ? 0.85 : 0.95) << mode;
        for (const char* f : {"precision", "recall", "threshold", "sel2d", "baseline"}) EXPECT_TRUE(aj.contains(f)) << f;
        for (const char* t : {"evaluation", "refinement", "render", "total"}) EXPECT_TRUE(aj["timings_s"].contains(t)) << t;
        EXPECT_TRUE(aj["baseline"].contains("dice"));
        const Volume target = io::read_volume(out);
        EXPECT_EQ(target.dims, (std::array<std::size_t, 3>{32, 32, 32}));
        EXPECT_TRUE(std::filesystem::exists(dir / (std::string(mode) + "_refinement.png")));
        EXPECT_TRUE(std::filesystem::exists(dir / (std::string(mode) + ".png")));
    }
    // As a template on a volume without labels: the template's threshold, the largest component.
    const auto bare = run_vistf("rules apply " + volume + " --rules " + q(dir / "r.json") + " -o " + q(dir / "bare.nii") + " --report " + q(dir / "br.json"));
    ASSERT_EQ(bare.code, 0) << bare.err;
    const auto bj = read_json(dir / "br.json");
    EXPECT_FALSE(bj.contains("dice"));
    const Volume a = io::read_volume(dir / "bare.nii"), b = io::read_volume(dir / "thesis.nii.gz");
    std::size_t both = 0, either = 0;
    for (std::size_t i = 0; i < a.voxel_count(); ++i) {
        both += a.data[i] != std::byte{0} && b.data[i] != std::byte{0};
        either += a.data[i] != std::byte{0} || b.data[i] != std::byte{0};
    }
    EXPECT_GT(static_cast<double>(both) / static_cast<double>(either), 0.9) << "the template finds the same ball";
}

TEST(CliRules, BadInputIsRefusedClearly) {
    const auto dir = test::scratch_dir();
    write_phantom(dir);
    const std::string volume = q(dir / "p.nhdr"), labels = q(dir / "l.nhdr"), out = " -o " + q(dir / "r.json");
    struct Case {
        std::string args;
        int code;
        const char* says;
    };
    std::ofstream(dir / "small.nhdr") << "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 16 32 32\nencoding: raw\ndata file: l.raw\n";
    std::ofstream(dir / "bad.json") << "{\"format\": \"vistf-rules\", \"version\": 1}";
    std::ofstream(dir / "keep.nii") << "precious";
    const std::vector<Case> cases{
        {"rules learn " + volume + out, 2, "--labels"},
        {"rules learn " + volume + " --labels " + labels + " --slices 40" + out, 3, "outside the grid"},
        {"rules learn " + volume + " --labels " + labels + " --slices 1" + out, 3, "no target voxel"},
        {"rules learn " + volume + " --labels " + q(dir / "small.nhdr") + out, 3, "differs"},
        {"rules learn " + volume + " --labels " + labels + " --attributes int,hue" + out, 2, "attributes"},
        {"rules learn " + volume + " --labels " + labels + " --window 4" + out, 2, "window"},
        {"rules learn " + volume + " --labels a.png,b.png --slices 3" + out, 2, "one per slice"},
        {"rules learn " + volume + " --labels " + labels + " -o " + q(dir / "r.txt"), 2, ".json"},
        {"rules apply " + volume + " --rules " + q(dir / "bad.json") + " -o " + q(dir / "keep.nii"), 3, "bad.json"},
        {"rules apply " + volume + " --rules " + q(dir / "bad.json") + " --refine learned -o " + q(dir / "t.nii"), 2, "--labels"},
        {"rules apply " + volume + " -o " + q(dir / "t.nii"), 2, "--rules"},
        {"rules frobnicate " + volume, 2, "learn or apply"},
    };
    for (const auto& c : cases) {
        const auto r = run_vistf(c.args);
        EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.err;
        EXPECT_NE(r.err.find(c.says), std::string::npos) << c.args << "\n" << r.err;
    }
    EXPECT_EQ(test::slurp(dir / "keep.nii"), "precious") << "a failed apply leaves its output alone";
    EXPECT_FALSE(std::filesystem::exists(dir / "r.json"));
}

// The ch2 brain goal (Dice >= 0.90 from three slices, above the interval baseline) is checked
// by CliReadme.RulesWalkThroughRunsAsWritten on the README's own commands.

// The brain1 tumour from its two largest slices (15, 16), standard-deviation rules, the
// thesis's refinement: the faithful mode's goal.
TEST(CliRules, Brain1TumourFromTwoSlices) {
    const auto image = test::shared_data("mr/pyradiomics/brain1_image.nrrd"), label = test::shared_data("mr/pyradiomics/brain1_label.nrrd");
    VISTF_REQUIRE_SHARED(image);
    VISTF_REQUIRE_SHARED(label);
    const auto dir = test::scratch_dir();
    ASSERT_EQ(run_vistf("--quiet rules learn " + q(image) + " --labels " + q(label) + " --slices 15,16 --attributes std -o " + q(dir / "r.json")).code, 0);
    const auto apply = run_vistf("--quiet rules apply " + q(image) + " --rules " + q(dir / "r.json") + " --labels " + q(label) + " --slices 15,16 -o " +
                                 q(dir / "t.nii.gz") + " --report " + q(dir / "a.json"));
    ASSERT_EQ(apply.code, 0) << apply.err;
    EXPECT_GE(read_json(dir / "a.json")["dice"].get<double>(), 0.55);
}
