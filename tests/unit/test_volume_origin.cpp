// Volume::origin, the RAS+ mm of voxel (0,0,0)'s centre, as each reader fills it: against
// nibabel's affines of its own test data (NIfTI-1, NIfTI-2, MGH here; PAR/REC and MINC in
// test_parrec_minc.cpp's table), against real files whose headers say where they lie
// (../shared's NRRD and DICOM, pydicom's DICOM), on the corpus fixtures and variants of them;
// and io::write_nifti's sform and qform, which give a reader back the grid it was read with.
// The table was written by tests/unit/nibabel_reference.py affines (nibabel 5.0.0).
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "engine/io/bytes.hpp"
#include "engine/io/nifti_writer.hpp"
#include "engine/io/readers.hpp"
#include "engine/io/volume_reader.hpp"
#include "tests/support/paths.hpp"

using namespace vistf;

namespace origin_test {

using Vec3 = std::array<double, 3>;

const std::filesystem::path kNibabelData = "/usr/lib/python3/dist-packages/nibabel/tests/data";
const std::filesystem::path kPydicomData = "/usr/lib/python3/dist-packages/pydicom/data/test_files";

struct NibabelAffine {
    const char* file;
    std::array<Vec3, 3> columns;  ///< per grid axis (vistf's order), RAS+ mm per voxel
    Vec3 origin;                  ///< the translation
};

void PrintTo(const NibabelAffine& a, std::ostream* os) { *os << a.file; }

// clang-format off
const std::vector<NibabelAffine> kAffines = {
#include "tests/unit/nibabel_affines.inc"
};
// clang-format on

/// Where the volume says voxel index j's step goes: patient_axes[j] * spacing[j].
Vec3 column_of(const Volume& v, std::size_t j) {
    const auto& a = (*v.patient_axes)[j];
    return {a[0] * v.spacing[j], a[1] * v.spacing[j], a[2] * v.spacing[j]};
}

void expect_vec(const Vec3& got, const Vec3& want, double tol, const std::string& what) {
    for (std::size_t c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], tol * std::max(1.0, std::fabs(want[c]))) << what << " component " << c;
}

void expect_origin(const Volume& v, const Vec3& want, double tol = 1e-6) {
    ASSERT_TRUE(v.patient_axes.has_value()) << v.source;
    ASSERT_TRUE(v.origin.has_value()) << v.source;
    expect_vec(*v.origin, want, tol, v.source + " origin");
}

/// Both volumes on the same grid, placed alike (float32 header fields: `tol` relative).
void expect_same_placement(const Volume& a, const Volume& b, double tol) {
    ASSERT_EQ(a.dims, b.dims);
    ASSERT_TRUE(a.patient_axes && b.patient_axes) << a.source << " / " << b.source;
    for (std::size_t j = 0; j < 3; ++j) expect_vec(column_of(b, j), column_of(a, j), tol, b.source + " axis " + std::to_string(j));
    ASSERT_EQ(a.origin.has_value(), b.origin.has_value()) << a.source << " / " << b.source;
    if (a.origin) expect_vec(*b.origin, *a.origin, tol, b.source + " origin");
}

io::Bytes bytes_of(const std::string& s) { return io::Bytes(reinterpret_cast<const std::byte*>(s.data()), reinterpret_cast<const std::byte*>(s.data() + s.size())); }

void write_bytes(const std::filesystem::path& p, const io::Bytes& b) {
    std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

/// A NIfTI file's bytes with its int16 header field at `offset` set to `value` (a form code).
io::Bytes with_code(io::Bytes b, std::size_t offset, std::int16_t value) {
    std::memcpy(b.data() + offset, &value, sizeof value);
    return b;
}

/// A header-only NIfTI pair's .hdr, read with zeros for the .img it comes without.
Volume read_header_only(const std::filesystem::path& hdr, const io::Bytes& bytes) {
    return io::read_nifti(bytes, hdr.string(), [](const std::string&) { return io::Bytes(16u << 20); });
}

class NibabelAffineFile : public ::testing::TestWithParam<NibabelAffine> {};

}  // namespace origin_test

using namespace origin_test;

TEST_P(NibabelAffineFile, PlacesTheGridAsNibabelDoes) {
    const NibabelAffine& r = GetParam();
    const auto path = kNibabelData / r.file;
    VISTF_REQUIRE_PRESENT(std::filesystem::exists(path), path.string() << " is missing (scripts/setup.sh installs python3-nibabel)",
                          "skipped: " << path.string() << " is not present (apt-get install python3-nibabel: nibabel's test data)");
    const bool header_only = path.extension() == ".hdr";
    const Volume v = header_only ? read_header_only(path, io::read_file(path)) : io::read_volume(path);
    ASSERT_TRUE(v.patient_axes.has_value()) << r.file;
    for (std::size_t j = 0; j < 3; ++j) expect_vec(column_of(v, j), r.columns[j], 1e-5, std::string(r.file) + " axis " + std::to_string(j));
    expect_origin(v, r.origin, 1e-5);
}

INSTANTIATE_TEST_SUITE_P(Nibabel, NibabelAffineFile, ::testing::ValuesIn(kAffines), [](const auto& info) {
    std::string n = info.param.file;
    for (char& c : n)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return n;
});

// The qform alone (sform code 0) places the grid too, at its offsets: nibabel's files hold the
// same affine in both forms, so the one left is checked against the same numbers.
TEST(VolumeOrigin, NiftiQformOffsetsPlaceTheGridWithoutAnSform) {
    for (const char* file : {"anatomical.nii", "nifti2.hdr"}) {
        SCOPED_TRACE(file);
        const auto path = kNibabelData / file;
        VISTF_REQUIRE_PRESENT(std::filesystem::exists(path), path.string() << " is missing (scripts/setup.sh installs python3-nibabel)",
                              "skipped: " << path.string() << " is not present (apt-get install python3-nibabel)");
        const bool two = std::string(file) == "nifti2.hdr";
        const io::Bytes qform_only = two ? with_code(with_code(io::read_file(path), 348, 0), 350, 0) : with_code(io::read_file(path), 254, 0);
        const auto dir = test::scratch_dir();
        Volume v;
        if (two) {
            v = read_header_only(dir / file, qform_only);
        } else {
            write_bytes(dir / file, qform_only);
            v = io::read_volume(dir / file);
        }
        const auto want = std::find_if(kAffines.begin(), kAffines.end(), [&](const NibabelAffine& a) { return std::string(a.file) == file; });
        ASSERT_NE(want, kAffines.end());
        expect_origin(v, want->origin, 1e-5);
        for (std::size_t j = 0; j < 3; ++j) expect_vec(column_of(v, j), want->columns[j], 1e-5, "axis " + std::to_string(j));
        // Neither form: no orientation, and no origin.
        const io::Bytes neither = two ? with_code(with_code(qform_only, 344, 0), 346, 0) : with_code(qform_only, 252, 0);
        const Volume none = two ? read_header_only(dir / file, neither) : [&] {
            write_bytes(dir / "none.nii", neither);
            return io::read_volume(dir / "none.nii");
        }();
        EXPECT_FALSE(none.patient_axes);
        EXPECT_FALSE(none.origin);
    }
}

TEST(VolumeOrigin, CorpusFixturesSayWhereTheyLie) {
    // NIfTI: the sform's translation column (1, 2, 3); without a form, none.
    expect_origin(io::read_volume(test::corpus("good/sform.nii")), {1, 2, 3});
    EXPECT_FALSE(io::read_volume(test::corpus("good/le.nii")).origin);
    // MGH, LIA with c_ras 0: voxel (0,0,0) lies half the grid back along each axis, as
    // FreeSurfer's c_ras - Mdc * delta * dims / 2 says: x (-0.5 mm) x 4, y (-0.75 mm S) x 3,
    // z (2 mm A) x 2.
    for (const char* f : {"good/mgh_short.mgh", "good/mgz_short.mgz"}) {
        const Volume v = io::read_volume(test::corpus(f));
        expect_origin(v, {1, -2, 1.125});
        expect_vec((*v.patient_axes)[1], {0, 0, -1}, 1e-12, "y axis");
        EXPECT_TRUE(v.warnings.empty());
    }
    // DICOM: the first slice's Image Position (0, 0, 0); an RT dose stored last plane first
    // (offsets 0, -2) starts at the last frame, 2 mm below its Image Position.
    expect_origin(io::read_volume(test::corpus("good/dicom_series")), {0, 0, 0});
    expect_origin(io::read_volume(test::corpus("good/rtdose.dcm")), {0, 0, -2});
    // MINC (start 0) and PAR/REC (off-centre 0, nibabel's centring): vistf's conventions on the
    // fixture; nibabel's own files check the numbers (test_parrec_minc.cpp).
    expect_origin(io::read_volume(test::corpus("good/minc1.mnc")), {0, 0, 0});
    expect_origin(io::read_volume(test::corpus("good/minc2.mnc")), {0, 0, 0});
    expect_origin(io::read_volume(test::corpus("good/parrec.PAR")), {0.75, 0.75, -1});
    // No orientation, no origin: NRRD without a patient space, MetaImage without a
    // TransformMatrix, VTI.
    for (const char* f : {"good/directions.nrrd", "good/raw.mha", "good/appended_raw.vti"}) {
        const Volume v = io::read_volume(test::corpus(f));
        EXPECT_FALSE(v.patient_axes) << f;
        EXPECT_FALSE(v.origin) << f;
    }
}

TEST(VolumeOrigin, NrrdSpaceOriginTurnsIntoRas) {
    auto nrrd = [](const std::string& lines) {
        const io::Bytes b = bytes_of("NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\n" + lines + "encoding: raw\n\n" + std::string(8, '\1'));
        return io::read_nrrd(b, "o.nrrd", [](const std::string&) -> io::Bytes { return {}; });
    };
    const std::string lps = "space: left-posterior-superior\nspace directions: (2,0,0) (0,-1,0) (0,0,3)\n";
    expect_origin(nrrd(lps + "space origin: (10,-20,30)\n"), {-10, 20, 30});
    expect_origin(nrrd("space: RAS\nspace directions: (2,0,0) (0,1,0) (0,0,3)\nspace origin: (10,-20,30)\n"), {10, -20, 30});
    EXPECT_FALSE(nrrd(lps).origin);  // oriented, not placed
    EXPECT_FALSE(nrrd("space: 3D-right-handed\nspace directions: (1,0,0) (0,1,0) (0,0,1)\nspace origin: (1,2,3)\n").origin);
    const Volume bad = nrrd(lps + "space origin: (1,2)\n");
    EXPECT_TRUE(bad.patient_axes);
    EXPECT_FALSE(bad.origin);
    ASSERT_EQ(bad.warnings.size(), 1u);
    EXPECT_NE(bad.warnings[0].find("space origin"), std::string::npos) << bad.warnings[0];
}

TEST(VolumeOrigin, SharedNrrdAndDicomLieWhereTheirHeadersSay) {
    // brain1's header: LPS space origin (-99.609375, 99.609375, -78).
    const auto brain1 = test::shared_data("mr/pyradiomics/brain1_image.nrrd");
    VISTF_REQUIRE_SHARED(brain1);
    expect_origin(io::read_volume(brain1), {99.609374999999986, -99.609374999999986, -77.999999999999957});
    // breast1's: (-116.54304, -48.144654, 9.45) in LPS.
    expect_origin(io::read_volume(test::shared_data("mr/pyradiomics/breast1_image.nrrd")), {116.54304, 48.14465400000001, 9.4500000000000295});
    // The VS-SEG series: pydicom puts its lowest slice along the normal (1-001.dcm) at Image
    // Position (-106.32680907019, -123.07443807356, -92.000669002533), LPS.
    const auto series = test::shared_data("dicom/vs-seg-001-part");
    VISTF_REQUIRE_SHARED(series);
    expect_origin(io::read_volume(series), {106.32680907019, 123.07443807356, -92.000669002533});
}

TEST(VolumeOrigin, PydicomsFilesLieAtTheirImagePosition) {
    VISTF_REQUIRE_PRESENT(std::filesystem::exists(kPydicomData / "rtdose.dcm"), kPydicomData.string() << "/rtdose.dcm is missing (scripts/setup.sh installs python3-pydicom)",
                          "skipped: pydicom's test files are not installed (apt-get install python3-pydicom)");
    // Image Position (Patient) as pydicom reads it, LPS; the dose's offsets increase from 0.
    expect_origin(io::read_volume(kPydicomData / "rtdose.dcm"), {-189.43125, -199.43125, -761.87});
    expect_origin(io::read_volume(kPydicomData / "CT_small.dcm"), {158.135803, 179.035797, -75.699997});
    expect_origin(io::read_volume(kPydicomData / "MR_small.dcm"), {83.9063, 91.2, 6.6406});
}

TEST(VolumeOrigin, MetaImageTransformMatrixAndOffsetAreItksLps) {
    const io::Bytes raw = io::read_file(test::corpus("good/raw.mha"));
    std::string text(reinterpret_cast<const char*>(raw.data()), raw.size());
    const auto at = text.find("ElementType");
    ASSERT_NE(at, std::string::npos);
    auto with = [&](const std::string& lines) {
        const std::string t = text.substr(0, at) + lines + text.substr(at);
        return io::read_metaimage(bytes_of(t), "o.mha", [](const std::string&) -> io::Bytes { return {}; });
    };
    // Axis 0 along LPS +y (posterior: RAS -y), axis 1 along LPS -x (RAS +x), axis 2 superior.
    for (const char* key : {"Offset", "Origin", "Position"}) {
        const Volume v = with("TransformMatrix = 0 1 0 -1 0 0 0 0 1\n" + std::string(key) + " = 10 20 30\n");
        expect_origin(v, {-10, -20, 30});
        expect_vec((*v.patient_axes)[0], {0, -1, 0}, 1e-12, key);
        expect_vec((*v.patient_axes)[1], {1, 0, 0}, 1e-12, key);
        EXPECT_TRUE(v.warnings.empty()) << v.warnings.front();
    }
    const Volume unplaced = with("Offset = 10 20 30\n");  // no TransformMatrix: no orientation claimed
    EXPECT_FALSE(unplaced.patient_axes);
    EXPECT_FALSE(unplaced.origin);
    const Volume bad = with("TransformMatrix = 1 0 0 0 1 0 0 0 1\nOffset = 10 20\n");
    EXPECT_TRUE(bad.patient_axes);
    EXPECT_FALSE(bad.origin);
    ASSERT_EQ(bad.warnings.size(), 1u);
    EXPECT_NE(bad.warnings[0].find("Offset"), std::string::npos) << bad.warnings[0];
}

// write_nifti then read: the grid comes back where it was, from the sform and, where the axes
// are orthonormal, from the qform alone too (readers that prefer it see the same).
TEST(VolumeOrigin, WriteNiftiGivesTheGridBack) {
    const auto dir = test::scratch_dir();
    std::vector<Volume> inputs{io::read_volume(test::corpus("good/sform.nii")), io::read_volume(test::corpus("good/rtdose.dcm")),
                               io::read_volume(test::corpus("good/mgh_short.mgh")), io::read_volume(test::corpus("good/parrec.PAR"))};
    for (const char* f : {"example4d.nii.gz", "test.mgz", "small.mnc", "Phantom_EPI_3mm_cor_20APtrans_15RLrot_SENSE_15_1.PAR"})
        if (std::filesystem::exists(kNibabelData / f)) {
            if (std::string(f).ends_with(".PAR")) {
                const io::Bytes par = io::read_file(kNibabelData / f);
                inputs.push_back(io::read_parrec(par, f, [](const std::string&) { return io::Bytes(512000); }));
            } else {
                inputs.push_back(io::read_volume(kNibabelData / f));
            }
        }
    if (const auto brain1 = test::shared_data("mr/pyradiomics/brain1_image.nrrd"); std::filesystem::exists(brain1)) inputs.push_back(io::read_volume(brain1));
    for (std::size_t i = 0; i < inputs.size(); ++i) {
        const Volume& v = inputs[i];
        SCOPED_TRACE(v.source);
        ASSERT_TRUE(v.origin) << v.source;
        const auto out = dir / ("v" + std::to_string(i) + (i % 2 ? ".nii.gz" : ".nii"));
        io::write_nifti(out, v);
        const Volume back = io::read_volume(out);
        expect_same_placement(v, back, 2e-6);
        // test.mgz's axes are not orthogonal: no qform; the others have one that agrees.
        const bool orthonormal = v.source.find("test.mgz") == std::string::npos;
        const io::Bytes written = i % 2 ? io::inflate(io::read_file(out), std::size_t{1} << 30, out.string(), true) : io::read_file(out);
        std::int16_t qform_code = 0;
        std::memcpy(&qform_code, written.data() + 252, 2);
        EXPECT_EQ(qform_code, orthonormal ? 1 : 0);
        if (orthonormal) {
            // The header keeps b, c, d in float32 and a = sqrt(1 - b^2 - c^2 - d^2): near a
            // half turn (most left-handed grids, after qfac's flip) a carries ~sqrt(2^-24).
            write_bytes(dir / "qform.nii", with_code(written, 254, 0));
            expect_same_placement(v, io::read_volume(dir / "qform.nii"), 2e-3);
        }
    }
    // Oriented without a position: offset 0. Unoriented: no form, so no placement is claimed.
    Volume v = inputs[0];
    v.origin.reset();
    io::write_nifti(dir / "axes_only.nii", v);
    expect_origin(io::read_volume(dir / "axes_only.nii"), {0, 0, 0});
    v.patient_axes.reset();
    io::write_nifti(dir / "bare.nii", v);
    const Volume bare = io::read_volume(dir / "bare.nii");
    EXPECT_FALSE(bare.patient_axes);
    EXPECT_FALSE(bare.origin);
}
