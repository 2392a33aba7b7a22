// `vistf info` on Philips PAR/REC and MINC files: the corpus fixtures and, where Debian's
// python3-nibabel put them, nibabel's own; a truncated file exits 3 naming itself.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "tests/support/paths.hpp"
#include "tests/support/run_cli.hpp"

using namespace vistf;
using test::q;
using test::run_vistf;

TEST(CliParRecMinc, InfoReadsTheFormats) {
    for (const char* f : {"good/parrec.PAR", "good/parrec.REC", "good/parrec_v41.par", "good/minc1.mnc", "good/minc2.mnc"}) {
        const auto r = run_vistf("info " + q(test::corpus(f)));
        EXPECT_EQ(r.code, 0) << f << ": " << r.err;
        EXPECT_NE(r.out.find("4 x 3 x 2"), std::string::npos) << f << ": " << r.out;
    }
    const auto frames = run_vistf("info " + q(test::corpus("good/minc2_frames.mnc")) + " --frame 1");
    EXPECT_EQ(frames.code, 0) << frames.err;
    EXPECT_EQ(run_vistf("info " + q(test::corpus("good/parrec_dyn_v4.PAR")) + " --frame 2").code, 2);
}

TEST(CliParRecMinc, InfoReadsNibabelsFiles) {
    const std::filesystem::path data = "/usr/lib/python3/dist-packages/nibabel/tests/data";
    VISTF_REQUIRE_PRESENT(std::filesystem::exists(data / "small.mnc"), data.string() << " is missing (scripts/setup.sh installs python3-nibabel)",
                          "skipped: " << data.string() << " is not present (apt-get install python3-nibabel)");
    for (const char* f : {"phantom_EPI_asc_CLEAR_2_1.PAR", "small.mnc", "tiny.mnc", "minc2_4d.mnc"}) {
        const auto r = run_vistf("info " + q(data / f));
        EXPECT_EQ(r.code, 0) << f << ": " << r.err;
    }
    const auto t = run_vistf("info " + q(data / "phantom_truncated.PAR"));
    EXPECT_EQ(t.code, 3);
    EXPECT_NE(t.err.find("phantom_truncated.PAR"), std::string::npos) << t.err;
}

TEST(CliParRecMinc, TruncatedFilesExit3NamingTheFile) {
    const auto dir = test::scratch_dir();
    auto cut = [&](const char* from, const std::string& to, std::size_t drop) {
        std::ifstream in(test::corpus(from), std::ios::binary);
        std::string b((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        std::ofstream(dir / to, std::ios::binary) << b.substr(0, b.size() - drop);
    };
    cut("good/parrec.PAR", "cut.PAR", 0);
    cut("good/parrec.REC", "cut.REC", 10);
    cut("good/minc1.mnc", "cut1.mnc", 30);
    cut("good/minc2.mnc", "cut2.mnc", 3000);
    for (const char* f : {"cut.PAR", "cut1.mnc", "cut2.mnc"}) {
        const auto r = run_vistf("info " + q(dir / f));
        EXPECT_EQ(r.code, 3) << f << ": " << r.out << r.err;
        EXPECT_NE(r.err.find(f), std::string::npos) << r.err;
    }
}
