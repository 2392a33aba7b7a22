// `vistf rules learn` and `vistf rules apply` from the command line: a phantom end to end
// (reports, images, template reuse, determinism), bad input, and the quality goals on real
// data: the ch2 brain (Debian's mricron-data) and the brain1 tumour of ../shared/data.
#include <cmath>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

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

bool debian_nibabel() { return std::system("/usr/bin/python3 -c 'import nibabel' 2>/dev/null") == 0; }

/// tests/cli/nibabel_affine.py with `args`; its stdout.
std::string nibabel_affine(const std::string& args, const std::filesystem::path& dir) {
    const auto out = dir / "affine.txt";
    const std::string cmd = "/usr/bin/python3 " + q(test::source_dir() / "tests/cli/nibabel_affine.py") + " " + args + " > " + q(out);
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    return test::slurp(out);
}

/// The rows of each file's 3 x 4 affine as nibabel_affine.py prints them (the last 12 words of a line).
std::vector<std::array<double, 12>> affines_in(const std::string& text) {
    std::vector<std::array<double, 12>> out;
    std::istringstream lines(text);
    for (std::string line; std::getline(lines, line);) {
        std::istringstream words(line);
        std::vector<std::string> w;
        for (std::string x; words >> x;) w.push_back(x);
        if (w.size() < 12) continue;
        std::array<double, 12> a{};
        for (std::size_t k = 0; k < 12; ++k) a[k] = std::stod(w[w.size() - 12 + k]);
        out.push_back(a);
    }
    return out;
}

/// `target`'s affine as nibabel reads it is `input`'s (nibabel's, or a NRRD header's); so is
/// the target's qform alone, for readers that take that.
void expect_same_affine(const std::filesystem::path& input, const std::filesystem::path& target, const std::filesystem::path& dir) {
    const auto a = affines_in(nibabel_affine(q(input) + " " + q(target), dir));
    const auto qform = affines_in(nibabel_affine("--qform " + q(target), dir));
    ASSERT_EQ(a.size(), 2u) << input << " " << target;
    ASSERT_EQ(qform.size(), 1u) << target;
    for (std::size_t k = 0; k < 12; ++k) {
        EXPECT_NEAR(a[1][k], a[0][k], 1e-4 * std::max(1.0, std::fabs(a[0][k]))) << target.filename() << ": affine row " << k / 4 << " column " << k % 4;
        // float32 quaternion b, c, d: near a half turn, a = sqrt(1 - b^2 - c^2 - d^2) is good to ~3e-4
        EXPECT_NEAR(qform[0][k], a[0][k], 2e-3 * std::max(1.0, std::fabs(a[0][k]))) << target.filename() << ": qform row " << k / 4 << " column " << k % 4;
    }
}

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
    // The template stores the refinement learned from the labels, and the learning volume's profile.
    const auto tj = read_json(dir / "r.json");
    ASSERT_TRUE(tj.contains("refinement")) << tj.dump();
    ASSERT_TRUE(tj.contains("training")) << tj.dump();
    EXPECT_EQ(lj["refinement"]["threshold"], tj["refinement"]["threshold"]);
    EXPECT_EQ(lj["refinement"]["sel2d"], tj["refinement"]["sel2d"]);
    EXPECT_GT(tj["refinement"]["labelled_dice"].get<double>(), 0.9);
    EXPECT_NE(learn.out.find("learned refinement: threshold"), std::string::npos) << learn.out;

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
    // As a template on a volume without labels: by default the refinement it learned (the
    // same threshold and 2-D selection as --refine learned on the labels), the largest component.
    const auto bare = run_vistf("rules apply " + volume + " --rules " + q(dir / "r.json") + " -o " + q(dir / "bare.nii") + " --report " + q(dir / "br.json"));
    ASSERT_EQ(bare.code, 0) << bare.err;
    const auto bj = read_json(dir / "br.json");
    EXPECT_FALSE(bj.contains("dice"));
    EXPECT_EQ(bj["refine"], "template");
    EXPECT_EQ(bj["threshold"], tj["refinement"]["threshold"]);
    EXPECT_EQ(bj["sel2d"], tj["refinement"]["sel2d"]);
    // Its own learning volume fits it exactly.
    EXPECT_EQ(bj["template_fit"]["poor"], false) << bj.dump();
    for (const auto& [name, d] : bj["template_fit"]["js_divergence"].items()) EXPECT_DOUBLE_EQ(d.get<double>(), 0.0) << name;
    EXPECT_EQ(bare.err.find("warning"), std::string::npos) << bare.err;
    const Volume a = io::read_volume(dir / "bare.nii"), b = io::read_volume(dir / "learned.nii.gz");
    std::size_t both = 0, either = 0;
    for (std::size_t i = 0; i < a.voxel_count(); ++i) {
        both += a.data[i] != std::byte{0} && b.data[i] != std::byte{0};
        either += a.data[i] != std::byte{0} || b.data[i] != std::byte{0};
    }
    EXPECT_GT(static_cast<double>(both) / static_cast<double>(either), 0.9) << "the template finds the same ball";
}

// Issue 36 item 3: a template applied to a volume unlike its learning volume says so.
TEST(CliRules, APoorlyFittingVolumeIsWarnedAbout) {
    const auto dir = test::scratch_dir();
    write_phantom(dir);
    ASSERT_EQ(run_vistf("--quiet rules learn " + q(dir / "p.nhdr") + " --labels " + q(dir / "l.nhdr") + " --slices 12,19 --attributes int,std --window 3 -o " +
                        q(dir / "r.json")).code, 0);
    const auto other = dir / "other";
    std::filesystem::create_directories(other);
    test::write_rules_phantom(other, 12);  // the ball fills the shell: another anatomy
    const auto r = run_vistf("--quiet rules apply " + q(other / "p.nhdr") + " --rules " + q(dir / "r.json") + " -o " + q(dir / "t.nii") + " --report " +
                             q(dir / "a.json"));
    ASSERT_EQ(r.code, 0) << r.err;
    const auto aj = read_json(dir / "a.json");
    ASSERT_TRUE(aj.contains("template_fit")) << aj.dump();
    const auto& fit = aj["template_fit"];
    EXPECT_EQ(fit["poor"], true) << fit.dump();
    EXPECT_GT(fit["js_divergence"]["int"].get<double>(), fit["bounds"]["js_divergence"].get<double>()) << fit.dump();
    EXPECT_GT(fit["target_share"].get<double>(), 2 * fit["training_target_share"].get<double>()) << fit.dump();
    EXPECT_NE(r.err.find("vistf: warning: the volume's attributes are distributed unlike the learning volume's: int (D_JS"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("when the template was learned"), std::string::npos) << r.err;
    ASSERT_TRUE(aj.contains("warnings"));
    EXPECT_EQ(aj["warnings"].size(), 2u);

    // A template written before templates stored their refinement: the thesis's, said so.
    auto old = read_json(dir / "r.json");
    old.erase("refinement");
    old.erase("training");
    std::ofstream(dir / "old.json") << old.dump();
    const auto o = run_vistf("--quiet rules apply " + q(dir / "p.nhdr") + " --rules " + q(dir / "old.json") + " -o " + q(dir / "o.nii") + " --report " +
                             q(dir / "o.json"));
    ASSERT_EQ(o.code, 0) << o.err;
    EXPECT_EQ(read_json(dir / "o.json")["refine"], "thesis");
    EXPECT_FALSE(read_json(dir / "o.json").contains("template_fit"));
    EXPECT_NE(o.err.find("no learned refinement"), std::string::npos) << o.err;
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
        {"rules learn " + volume + " --labels a.png,b.png" + out, 2, "PNG masks need --slices"},
        {"rules learn " + volume + " --labels a.png --slices 3 --target-label 2" + out, 2, "--target-label applies to a label volume"},
        {"rules learn " + volume + " --labels " + labels + " --slices 3,x" + out, 2, "--slices takes slice indices"},
        {"rules learn " + volume + " --labels " + labels + " --axis w" + out, 2, "--axis must be x, y or z"},
        {"rules learn " + volume + " --labels " + labels + " --background-threshold 5 --no-background-removal" + out, 2,
         "give --background-threshold or --no-background-removal, not both"},
        {"rules learn " + volume + " --labels " + labels + " -o " + q(dir / "r.txt"), 2, ".json"},
        {"rules apply " + volume + " --rules " + q(dir / "bad.json") + " -o " + q(dir / "keep.nii"), 3, "bad.json"},
        {"rules apply " + volume + " --rules " + q(dir / "bad.json") + " --refine learned -o " + q(dir / "t.nii"), 2, "--labels"},
        {"rules apply " + volume + " --rules " + q(dir / "bad.json") + " --refine best -o " + q(dir / "t.nii"), 2, "template, thesis or learned"},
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

// Issue 32: the target volume lies where its input does. nibabel reads the same affine from
// both, for an oblique, left-handed NIfTI (sform and qform) and an MGZ (FreeSurfer's c_ras),
// each written by nibabel; brain1's NRRD below.
TEST(CliRules, TheTargetKeepsTheInputsOrientationAndOrigin) {
    VISTF_REQUIRE_PRESENT(debian_nibabel(), "python3-nibabel is missing; the set-up installs it",
                          "skipped: /usr/bin/python3 has no nibabel (apt-get install python3-nibabel)");
    const auto dir = test::scratch_dir();
    write_phantom(dir);
    ASSERT_EQ(run_vistf("--quiet rules learn " + q(dir / "p.nhdr") + " --labels " + q(dir / "l.nhdr") + " --slices 12,19 --attributes int --window 3 -o " +
                        q(dir / "r.json")).code, 0);
    const std::vector<std::pair<std::string, std::string>> inputs{
        // 1.2, 0.9, 1.5 mm; x and y turned 30 degrees about z, x mirrored (left-handed).
        {"oblique.nii.gz", "-1.0392304845413265 -0.45 0 -17.5  -0.6 0.7794228634059948 0 42.25  0 0 1.5 -8"},
        {"lia.mgz", "-1 0 0 12.5  0 0 0.8 -30  0 -1.1 0 7"},
    };
    for (const auto& [name, affine] : inputs) {
        SCOPED_TRACE(name);
        nibabel_affine("--write " + q(dir / "p.raw") + " 32 32 32 " + q(dir / name) + " " + affine, dir);
        const auto target = dir / ("t_" + name.substr(0, name.find('.')) + ".nii.gz");
        const auto apply = run_vistf("--quiet rules apply " + q(dir / name) + " --rules " + q(dir / "r.json") + " -o " + q(target));
        ASSERT_EQ(apply.code, 0) << apply.err;
        expect_same_affine(dir / name, target, dir);
    }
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
    // The target lies where the scan does (its NRRD header's LPS space origin and directions).
    if (debian_nibabel()) expect_same_affine(image, dir / "t.nii.gz", dir);
}
