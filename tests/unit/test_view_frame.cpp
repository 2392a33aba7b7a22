// Orientation (issue 15): readers take the patient axes from the file, views follow them
// (+y anterior with the head up), --up and --flip for files without one.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "engine/io/nifti_writer.hpp"
#include "engine/io/readers.hpp"
#include "engine/io/volume_reader.hpp"
#include "engine/render/camera.hpp"
#include "engine/util/errors.hpp"
#include "tests/support/paths.hpp"

using namespace vistf;

namespace {

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 cross(const Vec3& a, const Vec3& b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }

void expect_axes(const std::optional<PatientAxes>& got, const PatientAxes& want) {
    ASSERT_TRUE(got);
    for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) EXPECT_NEAR((*got)[j][k], want[j][k], 1e-5) << "axis " << j << " component " << k;
}

io::Bytes bytes_of(const std::string& s) {
    io::Bytes b(s.size());
    std::memcpy(b.data(), s.data(), s.size());
    return b;
}

Volume nrrd_with(const std::string& space_lines) {
    const std::string text = "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\n" + space_lines + "encoding: raw\n\n" + std::string(8, '\1');
    const io::Bytes b = bytes_of(text);
    return io::read_nrrd(b, "test.nrrd", [](const std::string&) -> io::Bytes { return {}; });
}

}  // namespace

TEST(ViewFrame, WithoutOrientationTheGridIsShownWithZUp) {
    const ViewFrame f = view_frame(std::nullopt);
    EXPECT_EQ(f.axis, (std::array<int, 3>{0, 1, 2}));
    EXPECT_EQ(f.sign, (std::array<int, 3>{1, 1, 1}));
    EXPECT_FALSE(f.mirrored());
    EXPECT_NE(f.convention.find("grid"), std::string::npos);
}

TEST(ViewFrame, PatientAxesPutTheAnteriorViewOnTheFaceWithTheHeadUp) {
    // A DICOM axial series: rows towards the patient's left, columns towards posterior.
    const PatientAxes lps = lps_to_ras({{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}});
    const ViewFrame f = view_frame(lps);
    EXPECT_FALSE(f.mirrored());
    CameraSpec spec;
    spec.frame = f;
    spec.axis_view = "+y";
    const Camera c = make_camera(spec, {100, 100, 100});
    EXPECT_LT(c.eye[1], 0);  // anterior is grid -y in LPS
    EXPECT_NEAR(c.up[2], 1, 1e-9);  // superior up
    // The patient's right (grid -x) appears on the image's left, as facing a person.
    EXPECT_LT(dot(c.right, {-1, 0, 0}), 0);
    EXPECT_NE(f.convention.find("patient"), std::string::npos);
}

TEST(ViewFrame, ObliqueAxesTurnByWholeAxesAndDegenerateOnesAreIgnored) {
    const ViewFrame f = view_frame(PatientAxes{{{0.1, 0.95, 0}, {0, 0.2, -0.9}, {0.99, 0, 0.1}}});
    EXPECT_EQ(f.axis, (std::array<int, 3>{2, 0, 1}));  // display x shows grid z, y grid x, z grid y
    EXPECT_EQ(f.sign, (std::array<int, 3>{1, 1, -1}));
    const ViewFrame d = view_frame(PatientAxes{{{1, 0, 0}, {0.9, 0.1, 0}, {0, 0, 1}}});
    EXPECT_EQ(d.axis, (std::array<int, 3>{0, 1, 2}));
    EXPECT_FALSE(normalized_axes(PatientAxes{{{1, 0, 0}, {1, 0, 0}, {0, 0, 1}}}));
    EXPECT_FALSE(normalized_axes(PatientAxes{{{0, 0, 0}, {0, 1, 0}, {0, 0, 1}}}));
}

TEST(ViewFrame, UpNamesTheGridAxisThatPointsUpAndFlipMirrors) {
    for (const std::string up : {"+x", "-x", "+y", "-y", "+z", "-z"}) {
        const ViewFrame f = view_frame(std::nullopt, parse_view_frame_options(up, {}));
        EXPECT_FALSE(f.mirrored()) << up;
        CameraSpec spec;
        spec.frame = f;
        spec.axis_view = "+y";
        const Camera c = make_camera(spec, {50, 60, 70});
        Vec3 want{0, 0, 0};
        want[static_cast<std::size_t>(up[1] - 'x')] = up[0] == '+' ? 1 : -1;
        EXPECT_NEAR(dot(c.up, want), 1, 1e-9) << up;
    }
    CameraSpec spec;
    spec.axis_view = "+y";
    const Camera plain = make_camera(spec, {50, 60, 70});
    EXPECT_LT(dot(cross(plain.right, plain.up), plain.forward), 0);
    const ViewFrame flipped = view_frame(std::nullopt, parse_view_frame_options(std::nullopt, {"x"}));
    EXPECT_TRUE(flipped.mirrored());
    spec.frame = flipped;
    const Camera c = make_camera(spec, {50, 60, 70});
    EXPECT_GT(dot(cross(c.right, c.up), c.forward), 0);  // a mirrored image
    EXPECT_THROW(parse_view_frame_options(std::string("z"), {}), UsageError);
    EXPECT_THROW(parse_view_frame_options(std::nullopt, {"w"}), UsageError);
    EXPECT_EQ(parse_view_frame_options(std::nullopt, {"x,z"}).flip.size(), 2u);
}

TEST(ViewFrame, NrrdPatientSpacesGiveRasAxes) {
    expect_axes(nrrd_with("space: left-posterior-superior\nspace directions: (2,0,0) (0,-1,0) (0,0,3)\n").patient_axes,
                {{{-1, 0, 0}, {0, 1, 0}, {0, 0, 1}}});
    expect_axes(nrrd_with("space: RAS\nspace directions: (0,1,0) (1,0,0) (0,0,-1)\n").patient_axes, {{{0, 1, 0}, {1, 0, 0}, {0, 0, -1}}});
    EXPECT_FALSE(nrrd_with("space: 3D-right-handed\nspace directions: (1,0,0) (0,1,0) (0,0,1)\n").patient_axes);
    EXPECT_FALSE(nrrd_with("spacings: 1 1 1\n").patient_axes);
}

TEST(ViewFrame, NiftiWritesTheOrientationItWasReadWithAndClaimsNoneWithout) {
    Volume v = nrrd_with("space: LPS\nspace directions: (0,2,0) (-1,0,0) (0,0,3)\n");
    ASSERT_TRUE(v.patient_axes);
    const auto dir = test::scratch_dir();
    io::write_nifti(dir / "o.nii", v);
    const Volume back = io::read_volume(dir / "o.nii");
    expect_axes(back.patient_axes, *v.patient_axes);
    EXPECT_NEAR(back.spacing[0], 2, 1e-6);
    v.patient_axes.reset();
    io::write_nifti(dir / "n.nii", v);
    EXPECT_FALSE(io::read_volume(dir / "n.nii").patient_axes);
}

TEST(ViewFrame, SharedScansCarryTheirOrientation) {
    const auto brain1 = test::shared_data("mr/pyradiomics/brain1_image.nrrd");
    VISTF_REQUIRE_SHARED(brain1);
    expect_axes(io::read_volume(brain1).patient_axes, {{{-1, 0, 0}, {0, 1, 0}, {0, 0, 1}}});
    EXPECT_FALSE(io::read_volume(test::shared_data("ct/headsq/quarter.nhdr")).patient_axes);  // "3D-left-handed": no patient axes
    const auto totalseg = io::read_volume(test::shared_data("ct/totalseg/example_ct_sm.nii.gz"));
    ASSERT_TRUE(totalseg.patient_axes);
    EXPECT_GT(std::fabs((*totalseg.patient_axes)[2][2]), 0.9);  // slices along the body axis
    const auto dicom = io::read_volume(test::shared_data("dicom/vs-seg-001-part"));
    ASSERT_TRUE(dicom.patient_axes);
    EXPECT_EQ(dicom.modality, "MR");
}
