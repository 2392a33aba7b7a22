// Every volume in ../shared/data loads with the dimensions, type and spacing that its
// README states. Skipped (with a message) where ../shared is absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include "engine/io/volume_reader.hpp"
#include "tests/support/paths.hpp"

using namespace vistf;

namespace {

struct Expected {
    const char* file;
    std::array<std::size_t, 3> dims;
    std::vector<ScalarType> types;   ///< any of these
    std::array<double, 3> spacing;   ///< {0,0,0}: "see header", not checked
};

void PrintTo(const Expected& e, std::ostream* os) { *os << e.file; }

class SharedVolume : public ::testing::TestWithParam<Expected> {};

}  // namespace

TEST_P(SharedVolume, LoadsAsTheReadmeStates) {
    const Expected& e = GetParam();
    const auto path = test::shared_data(e.file);
    VISTF_REQUIRE_SHARED(path);
    const Volume v = io::read_volume(path);
    EXPECT_EQ(v.dims, e.dims);
    EXPECT_NE(std::find(e.types.begin(), e.types.end(), v.type), e.types.end()) << "type " << scalar_name(v.type);
    if (e.spacing[0] > 0) {
        for (int a = 0; a < 3; ++a) EXPECT_NEAR(v.spacing[a], e.spacing[a], 0.01) << "axis " << a;
    }
    EXPECT_EQ(v.data.size(), v.byte_count());
}

using T = ScalarType;
INSTANTIATE_TEST_SUITE_P(
    Readme, SharedVolume,
    ::testing::Values(Expected{"ct/tooth.nrrd", {103, 94, 161}, {T::u8}, {1, 1, 1}},
                      Expected{"ct/engine.nii.gz", {256, 256, 128}, {T::u8}, {1, 1, 1}},
                      Expected{"ct/engine.vti", {256, 256, 128}, {T::u8}, {1, 1, 1}},
                      Expected{"ct/headsq/quarter.nhdr", {64, 64, 93}, {T::i16}, {3.2, 3.2, 1.5}},
                      Expected{"ct/totalseg/example_ct_sm.nii.gz", {122, 101, 30}, {T::i16}, {3, 3, 3}},
                      Expected{"ct/totalseg/example_ct.nii.gz", {122, 101, 112}, {T::i32}, {3, 3, 3}},
                      Expected{"ct/totalseg/example_seg.nii.gz", {122, 101, 30}, {T::u8, T::i16, T::u16, T::i32, T::f32}, {3, 3, 3}},
                      Expected{"mr/pyradiomics/brain1_image.nrrd", {256, 256, 25}, {T::i16}, {0.78, 0.78, 6.5}},
                      Expected{"mr/pyradiomics/brain1_label.nrrd", {256, 256, 25}, {T::i32}, {0.78, 0.78, 6.5}},
                      Expected{"mr/pyradiomics/breast1_image.nrrd", {45, 120, 21}, {T::i16}, {0, 0, 0}},
                      Expected{"mr/monai/anatomical.nii", {33, 41, 25}, {T::u8, T::i8, T::u16, T::i16, T::i32, T::f32, T::f64}, {0, 0, 0}},
                      Expected{"sim/hydrogen.vti", {64, 64, 64}, {T::f32}, {1, 1, 1}},
                      Expected{"sim/neghip.slc", {66, 66, 66}, {T::u8}, {1, 1, 1}},
                      Expected{"sim/fuel.nii.gz", {64, 33, 32}, {T::u8}, {1, 1, 1}},
                      Expected{"dicom/vs-seg-001-part", {512, 512, 40}, {T::u16, T::i16}, {0, 0, 0}}),
    [](const auto& param_info) {
        std::string n = param_info.param.file;
        for (char& c : n) if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
        return n;
    });

TEST(SharedData, EngineNiftiAndVtiAreTheSameScanRotated) {
    // Both hold the Engine CT; the NIfTI copy (haze removed) is stored with x and y
    // reversed (a RAS vs LPS convention). Readers keep voxels as stored, so the bright metal
    // voxels coincide only after flipping x and y.
    const auto a = test::shared_data("ct/engine.nii.gz"), b = test::shared_data("ct/engine.vti");
    VISTF_REQUIRE_SHARED(a);
    VISTF_REQUIRE_SHARED(b);
    const Volume va = io::read_volume(a), vb = io::read_volume(b);
    ASSERT_EQ(va.dims, vb.dims);
    auto overlap = [&](bool flip_xy) {
        std::size_t both = 0, either = 0;
        for (std::size_t z = 0; z < va.dims[2]; ++z)
            for (std::size_t y = 0; y < va.dims[1]; ++y)
                for (std::size_t x = 0; x < va.dims[0]; ++x) {
                    const std::size_t xb = flip_xy ? va.dims[0] - 1 - x : x, yb = flip_xy ? va.dims[1] - 1 - y : y;
                    const bool ba = va.value(va.index(x, y, z)) > 200, bb = vb.value(vb.index(xb, yb, z)) > 200;
                    both += ba && bb;
                    either += ba || bb;
                }
        return static_cast<double>(both) / static_cast<double>(std::max<std::size_t>(either, 1));
    };
    EXPECT_GT(overlap(true), 0.8);
    EXPECT_LT(overlap(false), 0.5);
}

TEST(SharedData, DicomSeriesIsSortedByPosition) {
    const auto dir = test::shared_data("dicom/vs-seg-001-part");
    VISTF_REQUIRE_SHARED(dir);
    const Volume v = io::read_volume(dir);
    EXPECT_GT(v.spacing[2], 0.0);
    // Neighbouring slices of a sorted head MRI are similar; a shuffled order would not be.
    const std::size_t plane = v.dims[0] * v.dims[1];
    auto diff = [&](std::size_t z0, std::size_t z1) {
        double d = 0;
        for (std::size_t i = 0; i < plane; ++i) d += std::fabs(v.value(z0 * plane + i) - v.value(z1 * plane + i));
        return d / static_cast<double>(plane);
    };
    double neighbours = 0, far = 0;
    for (std::size_t z = 0; z + 1 < v.dims[2]; ++z) neighbours += diff(z, z + 1);
    for (std::size_t z = 0; z + 20 < v.dims[2]; ++z) far += diff(z, z + 20);
    EXPECT_LT(neighbours / static_cast<double>(v.dims[2] - 1), far / static_cast<double>(v.dims[2] - 20));
}

TEST(SharedData, EmbeddedDefaultLoadsWhereInstalled) {
    const std::filesystem::path ch2 = "/usr/share/mricron/templates/ch2.nii.gz";
    if (!std::filesystem::exists(ch2)) GTEST_SKIP() << "skipped: " << ch2 << " not installed (apt-get install mricron-data)";
    const Volume v = io::read_volume(ch2);
    EXPECT_EQ(v.dims, (std::array<std::size_t, 3>{181, 217, 181}));
}
