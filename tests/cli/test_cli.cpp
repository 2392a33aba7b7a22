// The vistf command line: exit codes (0 ok, 2 usage, 3 bad input, 4 device), reports, and
// that a failed command leaves no output behind and overwrites nothing.
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/gpu_env.hpp"
#include "tests/support/paths.hpp"
#include "tests/support/run_cli.hpp"

using namespace vistf;
using test::run_vistf;

namespace {
using test::q;
}  // namespace

TEST(Cli, HelpListsTheCommands) {
    const auto r = run_vistf("--help");
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.out.find("devices"), std::string::npos);
    EXPECT_NE(r.out.find("info"), std::string::npos);
    EXPECT_EQ(run_vistf("info --help").code, 0);
    EXPECT_EQ(run_vistf("devices --help").code, 0);
}

TEST(Cli, UsageErrorsExitWith2) {
    EXPECT_EQ(run_vistf("").code, 2);
    EXPECT_EQ(run_vistf("frobnicate").code, 2);
    EXPECT_EQ(run_vistf("info").code, 2);
    const auto r = run_vistf("info " + q(test::corpus("good/le.nii")) + " --no-such-option");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("--no-such-option"), std::string::npos) << r.err;
    EXPECT_EQ(run_vistf("info " + q(test::corpus("good/volume.raw")) + " --dims 4x3 --type i16").code, 2);
    EXPECT_EQ(run_vistf("info " + q(test::corpus("good/volume.raw")) + " --dims 4x3x2 --type i17").code, 2);
    EXPECT_EQ(run_vistf("info " + q(test::corpus("good/le.nii")) + " --report /no/such/folder/r.json").code, 2);
}

TEST(Cli, InfoReportHasTheNamedFields) {
    const auto report = test::scratch_dir() / "r.json";
    const auto r = run_vistf("info " + q(test::corpus("good/gz.nii.gz")) + " --report " + q(report));
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(test::slurp(report));
    EXPECT_EQ(j["dims"], nlohmann::json::array({4, 3, 2}));
    EXPECT_EQ(j["spacing"], nlohmann::json::array({0.5, 0.75, 2.0}));
    EXPECT_EQ(j["type"], "i16");
    EXPECT_EQ(j["range"], nlohmann::json::array({0.0, 123.0}));
    EXPECT_TRUE(j["timings_s"].contains("read"));
    EXPECT_TRUE(j["timings_s"].contains("total"));
    // 4 x 3 x 2 i16 voxels as the renderer holds them: (4 + 1) x 3 x 2 texels of paired R16 levels
    // (4 B) and paired RGBA8 gradients (8 B).
    EXPECT_EQ(j["device_footprint"]["bytes"], 360);
    EXPECT_EQ(j["device_footprint"]["format"], "R16_UINT");
    EXPECT_EQ(j["device_footprint"]["layouts"]["plain"], 24 * (2 + 4));
    EXPECT_EQ(j["device_footprint"]["layouts"]["magnitude_only"], 24 * (2 + 1));
}

// One vocabulary in every report: "outputs" (what the command wrote besides the report),
// "timings_s"."total", the parameters it used.
TEST(Cli, ReportsListTheirOutputsTimingsAndParameters) {
    const auto dir = test::scratch_dir();
    const auto volume = q(test::corpus("good/gz.nii.gz"));
    struct Case {
        std::string command, report, parameter;
        std::size_t outputs;
    };
    for (const Case& c : {Case{"info " + volume, "info.json", "dims", 0},
                          Case{"igm-histogram " + volume + " --bins 16x8 -o " + q(dir / "h.npy") + " --png " + q(dir / "h.png"), "igm.json", "bins", 2},
                          Case{"ncut " + q(dir / "h.npy") + " --k 2 -o " + q(dir / "l.png"), "ncut.json", "radius", 2}}) {
        const auto r = run_vistf(c.command + " --report " + q(dir / c.report));
        ASSERT_EQ(r.code, 0) << c.command << "\n" << r.err;
        const auto j = nlohmann::json::parse(test::slurp(dir / c.report));
        ASSERT_TRUE(j.contains("outputs") && j["outputs"].is_array()) << c.report;
        EXPECT_EQ(j["outputs"].size(), c.outputs) << c.report;
        EXPECT_TRUE(j["timings_s"].contains("total")) << c.report;
        EXPECT_TRUE(j.contains(c.parameter)) << c.report;
    }
}

TEST(Cli, RawInputNeedsMatchingLayout) {
    const auto raw = q(test::corpus("good/volume.raw"));
    const auto ok = run_vistf("info " + raw + " --dims 4x3x2 --type i16 --spacing 0.5,0.75,2");
    EXPECT_EQ(ok.code, 0) << ok.err;
    EXPECT_NE(ok.out.find("0.5 x 0.75 x 2"), std::string::npos) << ok.out;
    const auto bad = run_vistf("info " + raw + " --dims 4x3x3 --type i16");
    EXPECT_EQ(bad.code, 3);
    EXPECT_NE(bad.err.find("volume.raw"), std::string::npos) << bad.err;
}

TEST(Cli, BadInputExits3AndLeavesExistingOutputsAlone) {
    const auto dir = test::scratch_dir();
    const auto report = dir / "r.json";
    std::ofstream(report) << "previous";
    std::ifstream list(test::corpus("bad/EXPECTED.txt"));
    std::string line;
    while (std::getline(list, line)) {
        if (line.empty() || line[0] == '#') continue;
        const std::string file = line.substr(0, line.find('\t'));
        const auto r = run_vistf("info " + q(test::corpus("bad/" + file)) + " --report " + q(report));
        EXPECT_EQ(r.code, 3) << file << ": " << r.err;
        EXPECT_NE(r.err.find(file), std::string::npos) << file << ": the message does not name the file: " << r.err;
        EXPECT_EQ(test::slurp(report), "previous") << file << " overwrote the report";
    }
    EXPECT_EQ(run_vistf("info " + q(dir / "does-not-exist.nii")).code, 3);
}

TEST(Cli, DevicesListsTheChosenDevice) {
    const auto report = test::scratch_dir() / "d.json";
    const auto r = run_vistf("devices --report " + q(report));
    if (r.code == 4 && !test::in_ci()) GTEST_SKIP() << "skipped: no usable Vulkan device: " << r.out;
    ASSERT_EQ(r.code, 0) << r.out << r.err;
    const auto j = nlohmann::json::parse(test::slurp(report));
    ASSERT_TRUE(j.contains("chosen"));
    EXPECT_NE(r.out.find("*"), std::string::npos);
}

TEST(Cli, UnknownDeviceExits4) {
    const auto r = run_vistf("--device no-such-gpu info " + q(test::corpus("good/le.nii")) + " --check-device");
    EXPECT_EQ(r.code, 4) << r.err;
    EXPECT_NE(r.err.find("no-such-gpu"), std::string::npos) << r.err;
}

TEST(Cli, ValidationRunIsClean) {
    const auto r = run_vistf("info " + q(test::corpus("good/le.nii")) + " --check-device", "VISTF_VALIDATION=1");
    if (r.code == 4 && !test::in_ci()) GTEST_SKIP() << "skipped: no usable Vulkan device: " << r.err;
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err.find("validation"), std::string::npos) << r.err;
}

TEST(Cli, FrameOptionPicksTheVolumeAndTheReportSaysWhich) {
    const auto dir = test::scratch_dir();
    const auto r = run_vistf("info " + q(test::corpus("good/frames2.nii")) + " --frame 1 --report " + q(dir / "r.json"));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("frame     1 of 2"), std::string::npos) << r.out;
    const auto j = nlohmann::json::parse(test::slurp(dir / "r.json"));
    EXPECT_EQ(j["frame"], 1);
    EXPECT_EQ(j["frames"], 2);
    EXPECT_EQ(j["range"][0], 1000.0);
    const auto out_of_range = run_vistf("info " + q(test::corpus("good/frames2.nii")) + " --frame 2");
    EXPECT_EQ(out_of_range.code, 2);
    EXPECT_NE(out_of_range.err.find("--frame must be in 0..1"), std::string::npos) << out_of_range.err;
    const auto mgz = run_vistf("info " + q(test::corpus("good/mgz_short.mgz")) + " --report " + q(dir / "m.json"));
    ASSERT_EQ(mgz.code, 0) << mgz.err;
    EXPECT_EQ(nlohmann::json::parse(test::slurp(dir / "m.json"))["frames"], 1);
}

// What a reader repaired or chose (here: the first volume of a 4-D file) is said by every
// command that reads a volume, on stderr and in its report, not by `info` alone.
TEST(Cli, EveryCommandSaysWhatTheReaderChose) {
    const auto dir = test::scratch_dir();
    const std::string file = q(test::corpus("good/frames2.nii"));
    for (const std::string command : {"render " + file + " --tf mr-head --size 32x32 -o " + q(dir / "r.png"),
                                      "auto-tf " + file + " --iterations 1 -o " + q(dir / "tf.json"),
                                      "igm-histogram " + file + " -o " + q(dir / "h.npy")}) {
        SCOPED_TRACE(command);
        const auto r = run_vistf(command + " --report " + q(dir / "report.json"));
        ASSERT_EQ(r.code, 0) << r.err;
        EXPECT_NE(r.err.find("has 2 volumes (4-D); using the first"), std::string::npos) << r.err;
        const auto warnings = nlohmann::json::parse(test::slurp(dir / "report.json")).at("warnings");
        ASSERT_FALSE(warnings.empty());
        EXPECT_NE(warnings[0].get<std::string>().find("4-D"), std::string::npos) << warnings;
    }
}

TEST(Cli, TheDicomDecodersOwnTextShowsOnlyUnderVerbose) {
    // This slice's JPEG stream makes the JPEG library inside GDCM print its complaint and fail,
    // whatever flags vistf was built with (Debian's library decides, not our build): the user
    // sees one line naming the file; --verbose adds what GDCM printed.
    const std::string file = "'" + test::corpus("bad/dicom_gdcm_prints").string() + "'";
    const auto plain = run_vistf("info " + file);
    EXPECT_EQ(plain.code, 3) << plain.err;
    EXPECT_NE(plain.err.find("dicom_gdcm_prints/jpeg_bad_marker.dcm: cannot decode pixel data"), std::string::npos) << plain.err;
    EXPECT_EQ(std::count(plain.err.begin(), plain.err.end(), '\n'), 1) << plain.err;
    const auto verbose = run_vistf("--verbose info " + file);
    EXPECT_EQ(verbose.code, 3) << verbose.err;
    EXPECT_NE(verbose.err.find("the DICOM decoder (GDCM) printed:"), std::string::npos) << verbose.err;
    EXPECT_NE(verbose.err.find("Unsupported marker type 0x5a"), std::string::npos) << verbose.err;
    EXPECT_GT(verbose.err.size(), plain.err.size() + 40) << verbose.err;
}

TEST(Cli, MessagesSayWhatIsWrongInTheWordsOfEveryOther) {
    const auto dir = test::scratch_dir();
    const auto volume = test::corpus("good/le.nii");
    // A volume given to structures is no session: said so, not "its sidecar ... is missing".
    auto r = run_vistf("structures " + q(volume) + " --list");
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("not a vistf cluster session"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("sidecar"), std::string::npos) << r.err;
    std::ofstream(dir / "notes.json") << "some notes";
    r = run_vistf("structures " + q(dir / "notes.json") + " --list");
    EXPECT_EQ(r.code, 3);
    EXPECT_NE(r.err.find("not a vistf cluster session"), std::string::npos) << r.err;
    // A value quoted as every other message quotes it.
    r = run_vistf("auto-tf " + q(volume) + " --target brain -o " + q(dir / "t.json"));
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("got \"brain\""), std::string::npos) << r.err;
    // --frame: not a bound nobody has, but what a frame number is.
    r = run_vistf("info " + q(volume) + " --frame x");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("--frame must be a frame number"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("1099511627776"), std::string::npos) << r.err;
}
