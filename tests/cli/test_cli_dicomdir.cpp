// `vistf info DICOMDIR` lists a disc; `--series N|UID` opens one of its series in every
// command; RT dose files read. On the corpus disc (tests/corpus/good/dicomdir: the fixture and
// the fixture + 1000) and on pydicom's test files (python3-pydicom), whose expected values are
// pydicom's reading of them.
#include <gtest/gtest.h>

#include "tests/support/paths.hpp"
#include "tests/support/run_cli.hpp"

using namespace vistf;
using test::q;
using test::run_vistf;

namespace {

const std::filesystem::path kPydicom = "/usr/lib/python3/dist-packages/pydicom/data/test_files";
const std::string kUid1 = "1.2.826.0.1.3680043.2.1125.77.2", kUid2 = "1.2.826.0.1.3680043.2.1125.77.5";

#define REQUIRE_PYDICOM_FILES()                                                                                                  \
    VISTF_REQUIRE_PRESENT(std::filesystem::exists(kPydicom / "dicomdirtests/DICOMDIR"),                                           \
                          kPydicom.string() << " is missing (scripts/setup.sh installs python3-pydicom)",                         \
                          "skipped: pydicom's test files are not installed (apt-get install python3-pydicom)")

}  // namespace

TEST(CliDicomdir, InfoListsPatientsStudiesAndSeries) {
    const auto dir = test::scratch_dir();
    const auto r = run_vistf("info " + q(test::corpus("good/dicomdir/DICOMDIR")) + " --report " + q(dir / "r.json"));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("DICOMDIR: 1 patients, 1 studies, 2 series"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("patient   Fixture^Vistf (ID VISTF1)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("fixture study, 20240101"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("1     CT, series 1, 2 files, 4 x 3 x 2  " + kUid1), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("2     CT, series 2, 2 files, 4 x 3 x 2  " + kUid2), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("--series N"), std::string::npos) << r.out;
    const auto j = test::read_json(dir / "r.json");
    EXPECT_EQ(j["format"], "dicomdir");
    EXPECT_EQ(j["dicomdir"]["series_count"], 2);
    EXPECT_EQ(j["dicomdir"]["patients"][0]["studies"][0]["series"][1]["uid"], kUid2);
}

TEST(CliDicomdir, SeriesOptionOpensTheSeriesItNames) {
    const auto disc = test::corpus("good/dicomdir");
    const auto by_number = run_vistf("info " + q(disc) + " --series 2");
    ASSERT_EQ(by_number.code, 0) << by_number.err;
    EXPECT_NE(by_number.out.find("dims      4 x 3 x 2"), std::string::npos) << by_number.out;
    EXPECT_NE(by_number.out.find("range     1000 ... 1123"), std::string::npos) << by_number.out;
    const auto by_uid = run_vistf("info " + q(disc / "DICOMDIR") + " --series " + kUid1);
    ASSERT_EQ(by_uid.code, 0) << by_uid.err;
    EXPECT_NE(by_uid.out.find("range     0 ... 123"), std::string::npos) << by_uid.out;
    // Any command takes it: render reads the same series.
    const auto dir = test::scratch_dir();
    const auto render = run_vistf("render " + q(disc) + " --series 2 --tf ct-bone --size 16x16 -o " + q(dir / "o.png") + " --report " + q(dir / "r.json"));
    ASSERT_EQ(render.code, 0) << render.err;
    EXPECT_EQ(test::read_json(dir / "r.json")["dims"], nlohmann::json({4, 3, 2}));
}

TEST(CliDicomdir, MissingOrBadSeriesNamesTheOptionAndTheChoices) {
    const auto disc = test::corpus("good/dicomdir");
    const auto dir = test::scratch_dir();
    for (const std::string& args : {"render " + q(disc) + " --tf ct-bone -o " + q(dir / "o.png"), "info " + q(disc) + " --series 7",
                                    "info " + q(disc) + " --series 1.2.3.4"}) {
        const auto r = run_vistf(args);
        EXPECT_EQ(r.code, 3) << args << "\n" << r.err;
        EXPECT_NE(r.err.find("--series"), std::string::npos) << r.err;
        EXPECT_NE(r.err.find("1  " + kUid1), std::string::npos) << r.err;
        EXPECT_NE(r.err.find("2  " + kUid2), std::string::npos) << r.err;
    }
    const auto not_a_disc = run_vistf("info " + q(test::corpus("good/le.nii")) + " --series 1");
    EXPECT_EQ(not_a_disc.code, 3);
    EXPECT_NE(not_a_disc.err.find("--series picks a series of a DICOMDIR"), std::string::npos) << not_a_disc.err;
}

TEST(CliDicomdir, SingleFrameRtDoseReads) {
    const auto r = run_vistf("info " + q(test::corpus("good/rtdose_1frame.dcm")));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("dims      4 x 3 x 1"), std::string::npos) << r.out;
    EXPECT_NE(r.err.find("holds one frame"), std::string::npos) << r.err;
}

// pydicom: DICOMDIR's series 4 is 4 CT slices of 16 x 16, series 6 5; rtdose_1frame.dcm is
// one 10 x 10 plane, dose = stored x 1e-6 Gy (0.795 ... 1.254).
TEST(CliDicomdir, PydicomsDiscAndDoses) {
    REQUIRE_PYDICOM_FILES();
    const auto disc = kPydicom / "dicomdirtests/DICOMDIR";
    const auto list = run_vistf("info " + q(disc));
    ASSERT_EQ(list.code, 0) << list.err;
    EXPECT_NE(list.out.find("DICOMDIR: 2 patients, 6 studies, 13 series"), std::string::npos) << list.out;
    EXPECT_NE(list.out.find("patient   Doe^Archibald (ID 77654033)"), std::string::npos) << list.out;
    const auto four = run_vistf("info " + q(disc) + " --series 4");
    ASSERT_EQ(four.code, 0) << four.err;
    EXPECT_NE(four.out.find("dims      16 x 16 x 4"), std::string::npos) << four.out;
    const auto six = run_vistf("info " + q(disc) + " --series 1.3.6.1.4.1.5962.1.1.0.0.0.1194734704.16302.0.6");
    ASSERT_EQ(six.code, 0) << six.err;
    EXPECT_NE(six.out.find("dims      16 x 16 x 5"), std::string::npos) << six.out;
    for (const char* f : {"DICOMDIR-bigEnd", "DICOMDIR-implicit", "DICOMDIR-reordered", "DICOMDIR-nopatient"}) {
        const auto r = run_vistf("info " + q(kPydicom / "dicomdirtests" / f));
        EXPECT_EQ(r.code, 0) << f << ": " << r.err;
        EXPECT_NE(r.out.find("6 studies, 13 series"), std::string::npos) << f << ": " << r.out;
    }
    // Its last record overruns the file: listed as DICOMDIR is, with a warning naming the cut.
    const auto cut = run_vistf("info " + q(kPydicom / "dicomdirtests/DICOMDIR-nooffset"));
    EXPECT_EQ(cut.code, 0) << cut.err;
    EXPECT_NE(cut.out.find("6 studies, 13 series"), std::string::npos) << cut.out;
    EXPECT_NE(cut.err.find("1 of its 52 directory records run past"), std::string::npos) << cut.err;
    const auto dose = run_vistf("info " + q(kPydicom / "rtdose_1frame.dcm"));
    ASSERT_EQ(dose.code, 0) << dose.err;
    EXPECT_NE(dose.out.find("dims      10 x 10 x 1"), std::string::npos) << dose.out;
    EXPECT_NE(dose.out.find("range     0.795 ... 1.254"), std::string::npos) << dose.out;
}
