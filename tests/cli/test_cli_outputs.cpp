// Guard rails on outputs, before any work: an output that is a folder, sits in a folder that
// cannot be written, or has an extension other than the format written there is a usage error
// (exit 2) naming the option, given even before the input is read (the input here does not
// exist, so reading it first would exit 3), and nothing is written.
#include <gtest/gtest.h>

#include "tests/support/paths.hpp"
#include "tests/support/run_cli.hpp"

using vistf::test::run_vistf;

TEST(CliOutputs, BadOutputNamesAreUsageErrorsBeforeTheInputIsRead) {
    const auto dir = vistf::test::scratch_dir();
    const std::string missing = "'" + (dir / "no-such-volume.nii").string() + "'", d = dir.string();
    const std::pair<std::string, std::string> cases[] = {
        {"render " + missing + " --tf ct-bone -o " + d + "/x.jpg", "-o " + d + "/x.jpg must end in .png"},
        {"render " + missing + " --tf ct-bone -o " + d, "-o must name a file"},
        {"render " + missing + " --tf ct-bone -o /proc/1/x.png", "not writable"},
        {"render " + missing + " --tf ct-bone -o " + d + "/x.png --save-tf " + d + "/tf.txt", "--save-tf"},
        {"igm-histogram " + missing + " -o " + d + "/h.png", "must end in .npy"},
        {"igm-histogram " + missing + " -o " + d + "/h.npy --png " + d + "/h.jpg", "--png"},
        {"auto-tf " + missing + " -o " + d + "/tf.png", "must end in .json"},
        {"auto-tf --compare " + missing + " -o " + d + "/x.json", "must end in .png"},
        {"auto-tf " + missing + " -o " + d + "/tf.json --render " + d + "/r.tif", "--render"},
        {"ncut " + missing + " --k 2 -o " + d + "/labels.csv", "must end in .png"},
        {"info " + missing + " --report " + d + "/r.txt", "--report"},
        {"attention saliency --image " + missing + " -o " + d + "/s.jpg", "must end in .png"},
    };
    for (const auto& [args, fragment] : cases) {
        const auto r = run_vistf(args);
        EXPECT_EQ(r.code, 2) << args << ": " << r.err;
        EXPECT_NE(r.err.find(fragment), std::string::npos) << args << ": " << r.err;
    }
    EXPECT_TRUE(std::filesystem::is_empty(dir)) << "a refused command wrote something";
}

TEST(CliOutputs, QuietSilencesTheWroteLines) {
    const auto dir = vistf::test::scratch_dir();
    const std::string base = "render '" + vistf::test::corpus("good/le.nii").string() + "' --tf ct-bone --size 16x16 --reference -o '";
    const auto loud = run_vistf(base + (dir / "a.png").string() + "'");
    ASSERT_EQ(loud.code, 0) << loud.err;
    EXPECT_NE(loud.out.find("wrote "), std::string::npos) << loud.out;
    const auto quiet = run_vistf("--quiet " + base + (dir / "b.png").string() + "'");
    ASSERT_EQ(quiet.code, 0) << quiet.err;
    EXPECT_EQ(quiet.out, "");
    // Progress goes; a warning stays (ct-bone on this non-HU phantom earns one).
    std::string err = quiet.err;
    for (std::size_t p; (p = err.find("vistf: warning: ")) != std::string::npos;) err.erase(p, err.find('\n', p) + 1 - p);
    EXPECT_EQ(err, "") << quiet.err;
    EXPECT_NE(quiet.err.find("warning: preset ct-bone"), std::string::npos) << quiet.err;
    EXPECT_TRUE(std::filesystem::exists(dir / "b.png"));
}
