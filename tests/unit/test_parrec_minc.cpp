// Philips PAR/REC and MINC 1/2: the readers against nibabel (the reference reader of both) on
// nibabel's own test data, and on the corpus fixtures (value x + 10y + 100z on 4 x 3 x 2).
// nibabel's files come with Debian's python3-nibabel (scripts/setup.sh); where they are absent
// those tests skip with a message. The expected numbers were written by
// tests/unit/nibabel_reference.py (nibabel 5.0.0, h5py 3.7 for MINC 2).
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "engine/io/readers.hpp"
#include "engine/io/volume_reader.hpp"
#include "engine/util/errors.hpp"
#include "tests/support/fixture_volume.hpp"
#include "tests/support/paths.hpp"

using namespace vistf;

namespace {

const std::filesystem::path kNibabelData = "/usr/lib/python3/dist-packages/nibabel/tests/data";

struct Sample {
    std::int64_t frame;
    double min, max, mean;
    std::array<double, 3> voxels;  ///< at (0,0,0), (X/2, Y/3, Z/2), (X-1, Y-1, Z-1)
};

struct Reference {
    const char* file;
    std::array<std::size_t, 3> dims;  ///< {0,0,0} with frames 0: nibabel refuses the file
    std::int64_t frames;
    std::array<double, 3> spacing;
    std::array<std::array<double, 3>, 3> axes;  ///< per grid axis, RAS+
    std::array<double, 3> origin;               ///< voxel (0,0,0)'s centre, RAS+ mm: the affine's translation
    std::size_t rec_bytes;                      ///< PAR: the REC size its header describes
    std::vector<Sample> samples;                ///< where the data is there (the REC, the .mnc)
};

void PrintTo(const Reference& r, std::ostream* os) { *os << r.file; }

// clang-format off
const std::vector<Reference> kReference = {
#include "tests/unit/nibabel_reference.inc"
};
// clang-format on

bool near(double a, double b) { return std::fabs(a - b) <= 1e-5 * std::max(1.0, std::fabs(b)); }

void expect_reference(const Volume& v, const Reference& r) {
    EXPECT_EQ(v.dims, r.dims);
    EXPECT_EQ(v.frames, r.frames);
    for (std::size_t a = 0; a < 3; ++a) EXPECT_NEAR(v.spacing[a], r.spacing[a], 1e-6) << "axis " << a;
    ASSERT_TRUE(v.patient_axes.has_value());
    for (std::size_t a = 0; a < 3; ++a)
        for (std::size_t c = 0; c < 3; ++c) EXPECT_NEAR((*v.patient_axes)[a][c], r.axes[a][c], 1e-6) << "axis " << a << " component " << c;
    ASSERT_TRUE(v.origin.has_value());
    for (std::size_t c = 0; c < 3; ++c) EXPECT_NEAR((*v.origin)[c], r.origin[c], 1e-4) << "origin component " << c;
}

class NibabelFile : public ::testing::TestWithParam<Reference> {};

}  // namespace

TEST_P(NibabelFile, ReadsAsNibabelDoes) {
    const Reference& r = GetParam();
    const auto path = kNibabelData / r.file;
    VISTF_REQUIRE_PRESENT(std::filesystem::exists(path), path.string() << " is missing (scripts/setup.sh installs python3-nibabel)",
                          "skipped: " << path.string() << " is not present (apt-get install python3-nibabel: nibabel's test data)");
    if (r.frames == 0) {  // nibabel refuses it; so do we, naming the file
        try {
            io::read_volume(path);
            ADD_FAILURE() << r.file << " was read; nibabel refuses it";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(r.file), std::string::npos) << e.what();
        }
        return;
    }
    if (r.samples.empty()) {
        // A PAR without its REC in nibabel's data: the header against nibabel's, on zero voxels.
        const io::Bytes par = io::read_file(path);
        const Volume v = io::read_parrec(par, path.string(), [&](const std::string&) { return io::Bytes(r.rec_bytes); });
        expect_reference(v, r);
        try {
            io::read_volume(path);
            ADD_FAILURE() << r.file << " was read without its REC";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(r.file), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find(".REC"), std::string::npos) << e.what();
        }
        return;
    }
    for (const Sample& s : r.samples) {
        const Volume v = io::read_volume(path, {.frame = s.frame});
        SCOPED_TRACE(std::string(r.file) + " frame " + std::to_string(s.frame));
        expect_reference(v, r);
        EXPECT_EQ(v.frame, s.frame);
        double lo = INFINITY, hi = -INFINITY, sum = 0;
        for (std::size_t i = 0; i < v.voxel_count(); ++i) {
            const double x = v.value(i);
            lo = std::min(lo, x);
            hi = std::max(hi, x);
            sum += x;
        }
        EXPECT_TRUE(near(lo, s.min)) << lo << " vs nibabel's " << s.min;
        EXPECT_TRUE(near(hi, s.max)) << hi << " vs nibabel's " << s.max;
        EXPECT_TRUE(near(sum / static_cast<double>(v.voxel_count()), s.mean)) << sum / static_cast<double>(v.voxel_count()) << " vs nibabel's " << s.mean;
        const std::size_t X = v.dims[0], Y = v.dims[1], Z = v.dims[2];
        const std::array<std::size_t, 3> at[3] = {{0, 0, 0}, {X / 2, Y / 3, Z / 2}, {X - 1, Y - 1, Z - 1}};
        for (int k = 0; k < 3; ++k) {
            const double x = v.value(v.index(at[k][0], at[k][1], at[k][2]));
            EXPECT_TRUE(near(x, s.voxels[k])) << "voxel " << at[k][0] << "," << at[k][1] << "," << at[k][2] << ": " << x << " vs nibabel's " << s.voxels[k];
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Nibabel, NibabelFile, ::testing::ValuesIn(kReference), [](const auto& info) {
    std::string n = info.param.file;
    for (char& c : n)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
    return n;
});

namespace {

using test::expect_fixture;

void expect_axes(const Volume& v, const std::array<std::array<double, 3>, 3>& axes) {
    ASSERT_TRUE(v.patient_axes.has_value()) << v.source;
    for (std::size_t a = 0; a < 3; ++a)
        for (std::size_t c = 0; c < 3; ++c) EXPECT_NEAR((*v.patient_axes)[a][c], axes[a][c], 1e-9) << v.source << " axis " << a;
}

std::string error_of(const std::filesystem::path& p, std::int64_t frame = 0) {
    try {
        io::read_volume(p, {.frame = frame});
    } catch (const InputError& e) {
        return e.what();
    }
    return "(read without an error)";
}

void write(const std::filesystem::path& p, const io::Bytes& b) {
    std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

}  // namespace

TEST(ParRec, FixturesReadWithTheirScalingAndOrientation) {
    const auto identity = [](int s) { return static_cast<double>(s); };
    const Volume v = io::read_volume(test::corpus("good/parrec.PAR"));
    EXPECT_EQ(v.format, "parrec");
    EXPECT_EQ(v.frames, 1);
    expect_fixture(v, 0, identity);
    // Transverse, no angulation: nibabel's affine flips x and y (Philips' LPS-like order).
    expect_axes(v, {{{-1, 0, 0}, {0, -1, 0}, {0, 0, 1}}});
    // Given the REC instead: the same volume.
    expect_fixture(io::read_volume(test::corpus("good/parrec.REC")), 0, identity);
    // V4.1 with rescale slope 2, intercept -5 (lower-case .par/.rec): DV = PV * 2 - 5.
    expect_fixture(io::read_volume(test::corpus("good/parrec_v41.par")), 0, [](int s) { return 2.0 * ((s + 5) / 2) - 5; });
}

TEST(ParRec, DynamicsAreFrames) {
    const auto path = test::corpus("good/parrec_dyn_v4.PAR");
    for (std::int64_t f : {0, 1}) {
        const Volume v = io::read_volume(path, {.frame = f});
        EXPECT_EQ(v.frames, 2);
        expect_fixture(v, f, [](int s) { return static_cast<double>(s); });
    }
    try {
        io::read_volume(path, {.frame = 2});
        ADD_FAILURE() << "frame 2 of 2 was read";
    } catch (const InvalidParameter& e) {
        EXPECT_EQ(e.name(), "frame");
        EXPECT_NE(std::string(e.what()).find("holds 2"), std::string::npos) << e.what();
    }
}

TEST(ParRec, BrokenFilesAreRefusedNamingTheFile) {
    const auto dir = test::scratch_dir();
    const io::Bytes par = io::read_file(test::corpus("good/parrec.PAR")), rec = io::read_file(test::corpus("good/parrec.REC"));
    write(dir / "cut.PAR", par);
    write(dir / "cut.REC", io::Bytes(rec.begin(), rec.end() - 2));
    std::string e = error_of(dir / "cut.PAR");
    EXPECT_NE(e.find("cut.PAR"), std::string::npos) << e;
    EXPECT_NE(e.find("truncated"), std::string::npos) << e;
    write(dir / "alone.PAR", par);
    e = error_of(dir / "alone.PAR");
    EXPECT_NE(e.find("alone.PAR"), std::string::npos) << e;
    EXPECT_NE(e.find("alone.REC"), std::string::npos) << e;

    std::string text(reinterpret_cast<const char*>(par.data()), par.size());
    auto variant = [&](const std::string& name, const std::string& from, const std::string& to) {
        std::string t = text;  // every occurrence replaced
        EXPECT_NE(t.find(from), std::string::npos) << from;
        for (auto at = t.find(from); at != std::string::npos; at = t.find(from, at + to.size())) t.replace(at, from.size(), to);
        write(dir / (name + ".PAR"), io::Bytes(reinterpret_cast<const std::byte*>(t.data()), reinterpret_cast<const std::byte*>(t.data() + t.size())));
        write(dir / (name + ".REC"), rec);
        return error_of(dir / (name + ".PAR"));
    };
    e = variant("v3", "export tool     V4.2", "export tool     V3");
    EXPECT_NE(e.find("PAR version V3 is not supported"), std::string::npos) << e;
    e = variant("slices", "Max. number of slices/locations    :   2", "Max. number of slices/locations    :   3");
    EXPECT_NE(e.find("slices.PAR"), std::string::npos) << e;
    EXPECT_NE(e.find("truncated or inconsistent"), std::string::npos) << e;
    e = variant("bits", " 16 100 ", " 12 100 ");
    EXPECT_NE(e.find("12-bit images are not supported"), std::string::npos) << e;
    e = variant("nan", " 0.5 0.75 ", " nan 0.75 ");
    EXPECT_NE(e.find("not a finite number"), std::string::npos) << e;
    // A header cut inside the image lines: a line with too few columns.
    const auto cut = text.rfind("  2 1 1");
    write(dir / "short.PAR", io::Bytes(par.begin(), par.begin() + static_cast<std::ptrdiff_t>(cut + 20)));
    write(dir / "short.REC", rec);
    e = error_of(dir / "short.PAR");
    EXPECT_NE(e.find("short.PAR: line"), std::string::npos) << e;
    EXPECT_NE(e.find("image columns"), std::string::npos) << e;
}

TEST(Minc, FixturesReadWithTheirScalingAndOrientation) {
    const auto identity = [](int s) { return static_cast<double>(s); };
    for (const char* f : {"good/minc1.mnc", "good/minc2.mnc"}) {
        const Volume v = io::read_volume(test::corpus(f));
        EXPECT_EQ(v.format, std::string(f).find("minc1") != std::string::npos ? "minc1" : "minc2");
        expect_fixture(v, 0, identity);
        expect_axes(v, {{{1, 0, 0}, {0, -1, 0}, {0, 0, 1}}});  // yspace's step is -0.75
        EXPECT_TRUE(v.warnings.empty());
    }
    for (const char* f : {"good/minc1_frames.mnc", "good/minc2_frames.mnc"}) {
        for (std::int64_t frame : {0, 1}) {
            const Volume v = io::read_volume(test::corpus(f), {.frame = frame});
            EXPECT_EQ(v.frames, 2);
            expect_fixture(v, frame, identity);
        }
        try {
            io::read_volume(test::corpus(f), {.frame = 2});
            ADD_FAILURE() << "frame 2 of " << f << " was read";
        } catch (const InvalidParameter& e) {
            EXPECT_EQ(e.name(), "frame");
        }
    }
}

TEST(Minc, BrokenFilesAreRefusedNamingTheFile) {
    const auto dir = test::scratch_dir();
    for (const char* f : {"minc1.mnc", "minc2.mnc", "minc2_frames.mnc", "minc1_frames.mnc"}) {
        const io::Bytes b = io::read_file(test::corpus(std::string("good/") + f));
        for (std::size_t keep : {b.size() - 1, b.size() / 2, std::size_t{40}, std::size_t{9}}) {
            const auto p = dir / ("cut" + std::to_string(keep) + "_" + f);
            write(p, io::Bytes(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(keep)));
            const std::string e = error_of(p);
            EXPECT_NE(e.find(p.filename().string()), std::string::npos) << keep << " bytes: " << e;
        }
    }
    // HDF5 that is not MINC 2, and netCDF that is not MINC.
    const io::Bytes hdf = io::read_file(test::corpus("good/minc2.mnc"));
    std::string t(reinterpret_cast<const char*>(hdf.data()), hdf.size());
    for (auto at = t.find("minc-2.0"); at != std::string::npos; at = t.find("minc-2.0", at + 1)) t.replace(at, 8, "mync-2.0");
    write(dir / "other.mnc", io::Bytes(reinterpret_cast<const std::byte*>(t.data()), reinterpret_cast<const std::byte*>(t.data() + t.size())));
    EXPECT_NE(error_of(dir / "other.mnc").find("other.mnc"), std::string::npos);
    const io::Bytes nc = io::read_file(test::corpus("good/minc1.mnc"));
    std::string u(reinterpret_cast<const char*>(nc.data()), nc.size());
    u.replace(u.find("image-min"), 9, "image+min");
    u.replace(u.rfind("image"), 5, "imago");
    write(dir / "nc.mnc", io::Bytes(reinterpret_cast<const std::byte*>(u.data()), reinterpret_cast<const std::byte*>(u.data() + u.size())));
    EXPECT_NE(error_of(dir / "nc.mnc").find("no \"image\" variable"), std::string::npos) << error_of(dir / "nc.mnc");
}

TEST(Minc, HdfLibraryFaultsDoNotReachUs) {
    // Files on which HDF5 itself reads past a buffer or leaks (tests/corpus/hdf5_faults/README.md).
    // Under ASan the child that reads them dies and the file is refused, naming it; without a
    // sanitizer HDF5 may read them. Either way vistf itself neither crashes nor leaks.
    for (const char* f : {"hdf5_faults/heap_overflow_in_H5Aexists.mnc", "hdf5_faults/leak_in_metadata_cache.mnc"}) {
        try {
            const Volume v = io::read_volume(test::corpus(f));
            EXPECT_EQ(v.data.size(), v.byte_count()) << f;
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(std::filesystem::path(f).filename().string()), std::string::npos) << e.what();
        }
    }
}
