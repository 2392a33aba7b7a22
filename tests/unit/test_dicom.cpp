// DICOM series written by GDCM in the test: slices given out of order with a rescale, and a
// folder that mixes two series.
#include <gdcmImageWriter.h>
#include <gdcmUIDGenerator.h>
#include <gdcmAttribute.h>
#include <sys/resource.h>

#include <gtest/gtest.h>

#include "engine/io/volume_reader.hpp"
#include "engine/util/errors.hpp"
#include "tests/support/paths.hpp"

using namespace vistf;

namespace {

// Writes a 4 x 3 CT slice at z (mm) whose stored values are base + x + 10 y.
void write_slice(const std::filesystem::path& file, const std::string& series_uid, double z, int base, double slope, double intercept) {
    gdcm::ImageWriter writer;
    gdcm::Image& img = writer.GetImage();
    img.SetNumberOfDimensions(2);
    img.SetDimension(0, 4);
    img.SetDimension(1, 3);
    img.SetPixelFormat(gdcm::PixelFormat(gdcm::PixelFormat::UINT16));
    img.SetPhotometricInterpretation(gdcm::PhotometricInterpretation::MONOCHROME2);
    img.SetSpacing(0, 0.5);
    img.SetSpacing(1, 0.75);
    img.SetOrigin(0, 0.0);
    img.SetOrigin(1, 0.0);
    img.SetOrigin(2, z);
    const double cosines[6] = {1, 0, 0, 0, 1, 0};
    img.SetDirectionCosines(cosines);
    img.SetSlope(slope);
    img.SetIntercept(intercept);
    std::vector<std::uint16_t> pixels(12);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 4; ++x) pixels[static_cast<std::size_t>(x + 4 * y)] = static_cast<std::uint16_t>(base + x + 10 * y);
    gdcm::DataElement pixel_data(gdcm::Tag(0x7fe0, 0x0010));
    pixel_data.SetByteValue(reinterpret_cast<const char*>(pixels.data()), static_cast<std::uint32_t>(pixels.size() * 2));
    img.SetDataElement(pixel_data);
    gdcm::DataSet& ds = writer.GetFile().GetDataSet();
    gdcm::Attribute<0x0020, 0x000e> series{series_uid};
    ds.Replace(series.GetAsDataElement());
    gdcm::Attribute<0x0008, 0x0060> modality{"CT"};
    ds.Replace(modality.GetAsDataElement());
    gdcm::Attribute<0x0008, 0x0016> sop_class{"1.2.840.10008.5.1.4.1.1.2"};  // CT Image Storage
    ds.Replace(sop_class.GetAsDataElement());
    writer.SetFileName(file.c_str());
    ASSERT_TRUE(writer.Write()) << "GDCM could not write " << file;
}

}  // namespace

TEST(Dicom, SortsSlicesByPositionAndAppliesRescale) {
    const auto dir = test::scratch_dir();
    // File names in the wrong order on purpose: positions decide.
    write_slice(dir / "a.dcm", "1.2.3.4.1", 4.0, 200, 2.0, -100.0);
    write_slice(dir / "b.dcm", "1.2.3.4.1", 0.0, 0, 2.0, -100.0);
    write_slice(dir / "c.dcm", "1.2.3.4.1", 2.0, 100, 2.0, -100.0);
    const Volume v = io::read_volume(dir);
    ASSERT_EQ(v.dims, (std::array<std::size_t, 3>{4, 3, 3}));
    EXPECT_NEAR(v.spacing[0], 0.5, 1e-6);
    EXPECT_NEAR(v.spacing[1], 0.75, 1e-6);
    EXPECT_NEAR(v.spacing[2], 2.0, 1e-6);
    for (std::size_t z = 0; z < 3; ++z)
        for (std::size_t y = 0; y < 3; ++y)
            for (std::size_t x = 0; x < 4; ++x)
                ASSERT_EQ(v.value(v.index(x, y, z)), 2.0 * static_cast<double>(100 * z + x + 10 * y) - 100.0);
    EXPECT_TRUE(is_signed(v.type));  // the intercept makes values negative
}

TEST(Dicom, RejectsAFolderWithTwoSeries) {
    const auto dir = test::scratch_dir();
    write_slice(dir / "s1.dcm", "1.2.3.4.1", 0.0, 0, 1.0, 0.0);
    write_slice(dir / "s2.dcm", "1.2.3.4.2", 1.0, 0, 1.0, 0.0);
    try {
        io::read_volume(dir);
        FAIL() << "a mixed-series folder was accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("mixes 2 DICOM series"), std::string::npos) << e.what();
    }
}

TEST(Dicom, RejectsAFolderWithoutDicom) {
    const auto dir = test::scratch_dir();
    std::ofstream(dir / "notes.txt") << "not an image\n";
    EXPECT_THROW(io::read_volume(dir), InputError);
    EXPECT_THROW(io::read_volume(test::scratch_dir()), InputError);  // empty folder
}

TEST(Dicom, LyingLengthFieldIsReportedWithoutTheMemoryItClaims) {
    // 266 bytes whose (0002,0001) length says 4 GiB: GDCM allocated and touched all of it
    // (a libFuzzer find). The decoder child's memory is bounded now, so it fails fast.
    EXPECT_THROW(io::read_volume(test::corpus("bad/dicom_lying_length.dcm")), InputError);
    rusage usage{};
    ASSERT_EQ(::getrusage(RUSAGE_CHILDREN, &usage), 0);
    EXPECT_LT(usage.ru_maxrss, 512L * 1024) << "the DICOM child peaked at " << usage.ru_maxrss / 1024 << " MiB";
}

// tests/corpus/colour (make_corpus.py): colour slices read as one luminance sample per pixel,
// (r, g, b) = (15 x, 30 y, 5 x y) mod 256 on 16 x 8 pixels.
TEST(Dicom, ColourIsReadAsLuminance) {
    struct Case {
        const char* file;
        int tolerance;  // 0: exact; YBR's Y was rounded by the generator; JPEG baseline is lossy
    };
    for (const Case c : {Case{"rgb.dcm", 0}, Case{"rgb_planar.dcm", 0}, Case{"jpeg_lossless_rgb.dcm", 0}, Case{"ybr_full.dcm", 1}, Case{"jpeg_ybr422.dcm", 4}}) {
        const Volume v = io::read_volume(test::corpus(std::string("colour/") + c.file));
        ASSERT_EQ(v.dims, (std::array<std::size_t, 3>{16, 8, 1})) << c.file;
        EXPECT_EQ(v.type, ScalarType::u8) << c.file;
        ASSERT_FALSE(v.warnings.empty()) << c.file;
        EXPECT_NE(v.warnings[0].find("read as luminance"), std::string::npos) << v.warnings[0];
        int worst = 0;
        for (int y = 0; y < 8; ++y)
            for (int x = 0; x < 16; ++x) {
                const int r = (x * 15) % 256, g = (y * 30) % 256, b = (x * y * 5) % 256;
                const long luma = std::lround(0.299 * r + 0.587 * g + 0.114 * b);
                worst = std::max(worst, static_cast<int>(std::abs(static_cast<long>(v.value(v.index(x, y, 0))) - luma)));
            }
        EXPECT_LE(worst, c.tolerance) << c.file;
    }
}

// RT dose (tests/corpus/good, make_corpus.py): Dose Grid Scaling 0.5 on stored 2 x the
// fixture. rtdose.dcm's Grid Frame Offset Vector decreases (0, -2): its frames are stored
// against the slice normal. rtdose_1frame.dcm has no Number of Frames, on which GDCM's RT dose
// spacing asserted (the decoder child aborted, "crashed with signal 6").
TEST(Dicom, RtDoseGridIsScaledAndOrderedByItsFrameOffsets) {
    const Volume v = io::read_volume(test::corpus("good/rtdose.dcm"));
    ASSERT_EQ(v.dims, (std::array<std::size_t, 3>{4, 3, 2}));
    EXPECT_NEAR(v.spacing[2], 2.0, 1e-9);
    EXPECT_EQ(v.modality, "RTDOSE");
    EXPECT_TRUE(v.warnings.empty()) << v.warnings[0];
    for (std::size_t z = 0; z < 2; ++z)
        for (std::size_t y = 0; y < 3; ++y)
            for (std::size_t x = 0; x < 4; ++x) ASSERT_EQ(v.value(v.index(x, y, z)), static_cast<double>(x + 10 * y + 100 * z)) << x << y << z;
}

TEST(Dicom, SingleFrameRtDoseIsOnePlane) {
    const Volume v = io::read_volume(test::corpus("good/rtdose_1frame.dcm"));
    ASSERT_EQ(v.dims, (std::array<std::size_t, 3>{4, 3, 1}));
    for (std::size_t y = 0; y < 3; ++y)
        for (std::size_t x = 0; x < 4; ++x) ASSERT_EQ(v.value(v.index(x, y, 0)), static_cast<double>(x + 10 * y));
    ASSERT_EQ(v.warnings.size(), 1u);
    EXPECT_NE(v.warnings[0].find("lists 2 frame positions, but it holds one frame"), std::string::npos) << v.warnings[0];
}

// pydicom's RT doses (python3-pydicom): 10 x 10 pixels of 10 mm, 15 frames 5 mm apart (one in
// the _1frame files, whose offset vector still lists 15), uncompressed little and big endian
// and RLE; dose = stored x 1e-6 Gy. Expected values are pydicom's pixel_array x DoseGridScaling.
TEST(Dicom, PydicomsRtDosesReadAsPydicomReadsThem) {
    const std::filesystem::path dir = "/usr/lib/python3/dist-packages/pydicom/data/test_files";
    VISTF_REQUIRE_PRESENT(std::filesystem::exists(dir / "rtdose.dcm"), dir.string() << "/rtdose.dcm is missing (scripts/setup.sh installs python3-pydicom)",
                          "skipped: pydicom's test files are not installed (apt-get install python3-pydicom)");
    for (const char* f : {"rtdose.dcm", "rtdose_expb.dcm", "rtdose_rle.dcm", "rtdose_1frame.dcm", "rtdose_expb_1frame.dcm", "rtdose_rle_1frame.dcm"}) {
        SCOPED_TRACE(f);
        const bool one = std::string(f).find("1frame") != std::string::npos;
        const Volume v = io::read_volume(dir / f);
        ASSERT_EQ(v.dims, (std::array<std::size_t, 3>{10, 10, one ? 1u : 15u}));
        EXPECT_NEAR(v.spacing[0], 10, 1e-9);
        EXPECT_NEAR(v.spacing[1], 10, 1e-9);
        if (!one) EXPECT_NEAR(v.spacing[2], 5, 1e-9);
        EXPECT_EQ(v.warnings.size(), one ? 1u : 0u);
        double lo = 1e9, hi = -1e9, sum = 0;
        for (std::size_t i = 0; i < v.voxel_count(); ++i) {
            lo = std::min(lo, v.value(i));
            hi = std::max(hi, v.value(i));
            sum += v.value(i);
        }
        EXPECT_NEAR(lo, 0.795, 1e-6);  // pydicom: 795000 ... 1254000 stored
        EXPECT_NEAR(hi, 1.254, 1e-6);
        EXPECT_NEAR(sum / static_cast<double>(v.voxel_count()), one ? 1.01378 : 1.0132733333, 1e-5);
    }
}
