// Every good fixture decodes to value(x,y,z) = x + 10y + 100z on 4 x 3 x 2 voxels with
// spacing (0.5, 0.75, 2); every bad fixture fails with its expected message.
#include <fstream>

#include <gtest/gtest.h>

#include <cctype>

#include "engine/io/payload.hpp"
#include "engine/io/volume_reader.hpp"
#include "engine/util/errors.hpp"
#include "tests/support/fixture_volume.hpp"
#include "tests/support/paths.hpp"

using namespace vistf;

namespace {

void expect_fixture_volume(const Volume& v) {
    test::expect_fixture(v, 0, [](int stored) { return static_cast<double>(stored); });
}

class GoodFixture : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(GoodFixture, DecodesToTheKnownVolume) {
    const Volume v = io::read_volume(test::corpus("good/" + GetParam()));
    expect_fixture_volume(v);
    EXPECT_TRUE(v.warnings.empty());
}

INSTANTIATE_TEST_SUITE_P(Formats, GoodFixture,
                         ::testing::Values("le.nii", "be.nii", "gz.nii.gz", "sform.nii", "pair.hdr", "u8_f32.nii", "n2_le.nii", "n2_be.nii",
                                           "n2_gz.nii.gz", "n2_pair.hdr", "mgh_uchar.mgh", "mgh_int.mgh", "mgh_float.mgh", "mgh_short.mgh",
                                           "mgz_short.mgz", "raw.nrrd",
                                           "big.nrrd", "gzip.nrrd", "ascii.nrrd", "directions.nrrd", "list.nhdr", "pattern.nhdr",
                                           "skip.nhdr", "raw.mha", "msb.mha", "zlib.mha", "detached.mhd", "appended_zlib.vti",
                                           "base64.vti", "base64_zlib.vti", "appended_raw.vti", "ascii.vti", "big_endian.vti",
                                           "rle.slc", "plain.slc", "dicom_series"),
                         [](const auto& param_info) {
                             std::string n = param_info.param;
                             for (char& c : n) if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                             return n;
                         });

TEST(Readers, MghTypesFramesAndFormats) {
    EXPECT_EQ(io::read_volume(test::corpus("good/mgh_uchar.mgh")).type, ScalarType::u8);
    EXPECT_EQ(io::read_volume(test::corpus("good/mgh_int.mgh")).type, ScalarType::i32);
    EXPECT_EQ(io::read_volume(test::corpus("good/mgh_float.mgh")).type, ScalarType::f32);
    EXPECT_EQ(io::read_volume(test::corpus("good/mgh_short.mgh")).format, "mgh");
    EXPECT_EQ(io::read_volume(test::corpus("good/mgz_short.mgz")).format, "mgz");
    EXPECT_EQ(io::read_volume(test::corpus("good/n2_le.nii")).format, "nifti2");
    const Volume two = io::read_volume(test::corpus("good/mgh_frames.mgh"));
    expect_fixture_volume(two);
    ASSERT_EQ(two.warnings.size(), 1u);
    EXPECT_NE(two.warnings[0].find("2 volumes (4-D); using the first"), std::string::npos) << two.warnings[0];
}

TEST(Readers, AnalyzePairsReadWithAnOrientationWarning) {
    for (const char* f : {"good/analyze_le.hdr", "good/analyze_be.hdr"}) {
        const Volume v = io::read_volume(test::corpus(f));
        expect_fixture_volume(v);
        EXPECT_EQ(v.format, "analyze");
        ASSERT_EQ(v.warnings.size(), 1u) << f;
        EXPECT_NE(v.warnings[0].find("orientation is ambiguous"), std::string::npos) << v.warnings[0];
    }
}

TEST(Readers, FrameChoosesTheVolumeOfA4DFile) {
    // Every 4-D fixture: frame f holds the fixture's values + 1000 f. The NRRDs hold their
    // volumes on the last and on the first (interleaved) axis; the DICOM series repeats each
    // position, with instance numbers that run against the temporal positions.
    for (const char* f : {"good/frames2.nii", "good/mgh_frames.mgh", "good/frames_last.nrrd", "good/frames_first.nrrd", "good/frames.mha",
                          "good/dicom_4d"}) {
        const Volume first = io::read_volume(test::corpus(f));
        expect_fixture_volume(first);
        EXPECT_EQ(first.frame, 0);
        EXPECT_EQ(first.frames, 2);
        const Volume second = io::read_volume(test::corpus(f), {.frame = 1});
        EXPECT_EQ(second.frame, 1);
        EXPECT_TRUE(second.warnings.empty()) << f;
        for (std::size_t i = 0; i < second.voxel_count(); ++i) ASSERT_EQ(second.value(i), first.value(i) + 1000) << f << " voxel " << i;
        EXPECT_THROW(io::read_volume(test::corpus(f), {.frame = 2}), InvalidParameter) << f;
    }
    EXPECT_EQ(io::read_volume(test::corpus("good/le.nii")).frames, 1);
    try {
        io::read_volume(test::corpus("good/raw.nrrd"), {.frame = 1});
        FAIL() << "--frame 1 of a one-volume NRRD was accepted";
    } catch (const InvalidParameter& e) {
        EXPECT_NE(std::string(e.what()).find("holds one volume"), std::string::npos) << e.what();
    }
}

TEST(Readers, ContentDecidesBeforeTheName) {
    // An MGZ named .nii.gz, an MGH named .nii and a NIfTI-2 named .mgh read by what they are.
    const auto dir = test::scratch_dir();
    const std::pair<const char*, const char*> renamed[] = {
        {"mgz_short.mgz", "x.nii.gz"}, {"mgh_short.mgh", "y.nii"}, {"n2_le.nii", "z.mgh"}, {"le.nii", "w.nrrd"}};
    for (const auto& [from, to] : renamed) {
        std::filesystem::copy_file(test::corpus(std::string("good/") + from), dir / to);
        expect_fixture_volume(io::read_volume(dir / to));
    }
}

TEST(Readers, KeepTheStoredType) {
    EXPECT_EQ(io::read_volume(test::corpus("good/le.nii")).type, ScalarType::i16);
    EXPECT_EQ(io::read_volume(test::corpus("good/u8_f32.nii")).type, ScalarType::f32);
    EXPECT_EQ(io::read_volume(test::corpus("good/rle.slc")).type, ScalarType::u8);
}

TEST(Readers, RawNeedsTheExactSize) {
    io::RawLayout raw{.dims = {4, 3, 2}, .type = ScalarType::i16, .spacing = {0.5, 0.75, 2.0}};
    expect_fixture_volume(io::read_volume(test::corpus("good/volume.raw"), {.raw = raw}));
    raw.dims = {4, 3, 3};
    EXPECT_THROW(io::read_volume(test::corpus("good/volume.raw"), {.raw = raw}), InputError);
}

TEST(BadCorpus, EveryFileFailsWithItsMessage) {
    std::ifstream list(test::corpus("bad/EXPECTED.txt"));
    ASSERT_TRUE(list) << "missing tests/corpus/bad/EXPECTED.txt";
    std::string line;
    int checked = 0;
    while (std::getline(list, line)) {
        if (line.empty() || line[0] == '#') continue;
        const auto tab = line.find('\t');
        const std::string file = line.substr(0, tab), fragment = line.substr(tab + 1);
        const auto path = test::corpus("bad/" + file);
        try {
            io::read_volume(path);
            ADD_FAILURE() << file << ": read without error, expected \"" << fragment << "\"";
        } catch (const InputError& e) {
            const std::string msg = e.what();
            EXPECT_NE(msg.find(fragment), std::string::npos) << file << ": message \"" << msg << "\" lacks \"" << fragment << "\"";
            EXPECT_NE(msg.find(file), std::string::npos) << file << ": message \"" << msg << "\" does not name the file";
        }
        ++checked;
    }
    EXPECT_GE(checked, 30);
}

TEST(Readers, RescaleFollowsTheSlope) {
    // scl_slope 2, scl_inter -5 on i16 data in [0, 123]: stays integral, range [-5, 241].
    const Volume v = io::read_volume(test::corpus("good/le.nii"));
    io::VolumeHeader h;
    h.dims = {4, 3, 2};
    h.type = ScalarType::i16;
    h.slope = 2;
    h.intercept = -5;
    const Volume r = io::make_volume(h, v.data, "rescaled");
    EXPECT_EQ(r.type, ScalarType::i16);
    EXPECT_EQ(r.value(r.index(3, 2, 1)), 2.0 * 123 - 5);
    h.slope = 0.5;
    const Volume f = io::make_volume(h, v.data, "rescaled");
    EXPECT_EQ(f.type, ScalarType::f32);
    EXPECT_FLOAT_EQ(static_cast<float>(f.value(f.index(1, 0, 0))), 0.5f - 5);
}

TEST(Readers, MemoryLimitIsEnforcedBeforeAllocating) {
    const std::size_t saved = io::max_volume_bytes();
    io::set_max_volume_bytes(40);  // the fixture needs 48 bytes
    EXPECT_THROW(io::read_volume(test::corpus("good/raw.nrrd")), InputError);
    io::set_max_volume_bytes(saved);
}
