// DICOMDIR: the corpus' disc (tests/corpus/good/dicomdir, make_corpus.py: two series, the
// fixture and the fixture + 1000, named in upper case and stored in lower case), the fuzzer's
// seeds (the same index stored otherwise), and pydicom's test DICOMDIRs (python3-pydicom), whose
// expected listing is pydicom's own reading of them.
#include <gtest/gtest.h>

#include "engine/io/dicomdir.hpp"
#include "engine/io/volume_reader.hpp"
#include "engine/util/errors.hpp"
#include "tests/support/paths.hpp"

using namespace vistf;

namespace {

namespace fs = std::filesystem;

const fs::path kPydicomDirs = "/usr/lib/python3/dist-packages/pydicom/data/test_files/dicomdirtests";
constexpr const char* kUid1 = "1.2.826.0.1.3680043.2.1125.77.2";
constexpr const char* kUid2 = "1.2.826.0.1.3680043.2.1125.77.5";

#define REQUIRE_PYDICOM()                                                                                                      \
    VISTF_REQUIRE_PRESENT(fs::exists(kPydicomDirs / "DICOMDIR"), kPydicomDirs.string() << " is missing (scripts/setup.sh installs python3-pydicom)", \
                          "skipped: pydicom's test files are not installed (apt-get install python3-pydicom)")

// The fixture's value at (x, y, z), plus `offset`, on 4 x 3 x 2 voxels.
void expect_fixture(const Volume& v, double offset) {
    ASSERT_EQ(v.dims, (std::array<std::size_t, 3>{4, 3, 2}));
    EXPECT_NEAR(v.spacing[2], 2.0, 1e-6);
    for (std::size_t z = 0; z < 2; ++z)
        for (std::size_t y = 0; y < 3; ++y)
            for (std::size_t x = 0; x < 4; ++x) ASSERT_EQ(v.value(v.index(x, y, z)), offset + static_cast<double>(x + 10 * y + 100 * z));
}

std::string error_of(const fs::path& p, const std::string& series) {
    io::ReadOptions o;
    o.series = series;
    try {
        io::read_volume(p, o);
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no InputError)";
}

// The corpus' disc with its DICOMDIR replaced by `index`.
fs::path disc_with(const fs::path& index) {
    const fs::path dir = test::scratch_dir();
    fs::copy(test::corpus("good/dicomdir"), dir, fs::copy_options::recursive);
    fs::copy_file(index, dir / "DICOMDIR", fs::copy_options::overwrite_existing);
    return dir;
}

void expect_two_series(const io::DicomdirListing& l) {
    ASSERT_EQ(l.patients.size(), 1u);
    EXPECT_EQ(l.patients[0].name, "Fixture^Vistf");
    EXPECT_EQ(l.patients[0].id, "VISTF1");
    ASSERT_EQ(l.studies.size(), 1u);
    EXPECT_EQ(l.studies[0].description, "fixture study");
    ASSERT_EQ(l.series.size(), 2u);
    EXPECT_EQ(l.series[0].uid, kUid1);
    EXPECT_EQ(l.series[1].uid, kUid2);
    for (const auto& s : l.series) {
        EXPECT_EQ(s.modality, "CT");
        EXPECT_EQ(s.files.size(), 2u);
        EXPECT_EQ(s.missing, 0u) << "names differ in case only: ser1/im1 for SER1\\IM1";
        EXPECT_EQ(s.dims, (std::array<std::int64_t, 3>{4, 3, 2}));
        EXPECT_FALSE(s.mixed_sizes);
    }
}

}  // namespace

TEST(Dicomdir, ListsPatientsStudiesAndSeriesWithTheirSizes) {
    const auto l = io::list_dicomdir(test::corpus("good/dicomdir/DICOMDIR"));
    expect_two_series(l);
    EXPECT_TRUE(l.warnings.empty());
    EXPECT_EQ(io::describe_series(l.series[0]), "CT, series 1, 2 files, 4 x 3 x 2");
}

TEST(Dicomdir, SeriesOptionOpensOneSeriesByNumberOrUid) {
    for (const fs::path& p : {test::corpus("good/dicomdir/DICOMDIR"), test::corpus("good/dicomdir")}) {  // the index, or the disc's folder
        io::ReadOptions o;
        o.series = "1";
        expect_fixture(io::read_volume(p, o), 0);
        o.series = "2";
        expect_fixture(io::read_volume(p, o), 1000);
        o.series = kUid2;
        const Volume v = io::read_volume(p, o);
        expect_fixture(v, 1000);
        EXPECT_NE(v.source.find("series 2"), std::string::npos) << v.source;
    }
    expect_fixture(io::read_volume(test::corpus("good/dicomdir_one")), 0);  // one series: no --series needed
}

TEST(Dicomdir, WithoutOrWithABadSeriesTheErrorListsTheChoices) {
    const fs::path disc = test::corpus("good/dicomdir/DICOMDIR");
    for (const std::string sel : {"", "3", "0", "1.2.3"}) {
        const std::string e = error_of(disc, sel);
        EXPECT_NE(e.find(disc.string()), std::string::npos) << e;
        EXPECT_NE(e.find("--series"), std::string::npos) << e;
        EXPECT_NE(e.find(std::string("1  ") + kUid1), std::string::npos) << e;
        EXPECT_NE(e.find(std::string("2  ") + kUid2), std::string::npos) << e;
        if (!sel.empty()) EXPECT_NE(e.find("--series " + sel), std::string::npos) << e;
    }
    EXPECT_NE(error_of(disc, "").find("lists 2 series"), std::string::npos);
    EXPECT_NE(error_of(test::corpus("good/dicom_series"), "1").find("no DICOMDIR"), std::string::npos);
    EXPECT_NE(error_of(test::corpus("dicomdir/missing"), "").find("1 of the 2 files it names are not on the disc"), std::string::npos);
}

TEST(Dicomdir, RecordsAreLinkedByOffsetsWhateverTheirOrderAndEncoding) {
    for (const char* seed : {"reordered.dcmdir", "implicit.dcmdir", "undefined_items.dcmdir"}) {
        const fs::path disc = disc_with(test::corpus(std::string("dicomdir/") + seed));
        const auto l = io::list_dicomdir(disc / "DICOMDIR");
        SCOPED_TRACE(seed);
        expect_two_series(l);
        EXPECT_TRUE(l.warnings.empty()) << l.warnings[0];
        io::ReadOptions o;
        o.series = "2";
        expect_fixture(io::read_volume(disc, o), 1000);
    }
    // Without offsets the records nest in the order they are stored, with a warning.
    const auto l = io::list_dicomdir(disc_with(test::corpus("dicomdir/no_offsets.dcmdir")) / "DICOMDIR");
    expect_two_series(l);
    ASSERT_EQ(l.warnings.size(), 1u);
    EXPECT_NE(l.warnings[0].find("nested in the order they are stored"), std::string::npos) << l.warnings[0];
    const auto empty = io::list_dicomdir(disc_with(test::corpus("dicomdir/empty.dcmdir")) / "DICOMDIR");
    EXPECT_TRUE(empty.series.empty());
    EXPECT_NE(error_of(test::corpus("dicomdir/empty.dcmdir"), "").find("lists no series"), std::string::npos);
}

TEST(Dicomdir, IsRecognisedByItsMediaStorageClass) {
    EXPECT_TRUE(io::dicomdir_at(test::corpus("good/dicomdir/DICOMDIR")));
    EXPECT_TRUE(io::dicomdir_at(test::corpus("dicomdir/implicit.dcmdir")));  // by its bytes, not its name
    EXPECT_FALSE(io::dicomdir_at(test::corpus("good/dicom_series/slice1.dcm")));
    EXPECT_FALSE(io::dicomdir_at(test::corpus("good/dicom_series")));
    EXPECT_FALSE(io::dicomdir_at(test::corpus("good/le.nii")));
}

// pydicom's reading (pydicom.fileset.FileSet, and its records): 2 patients, 6 studies and 13
// series, whichever way the index is encoded; series 4 is the CT of Doe^Archibald, 4 slices of
// 16 x 16, series 6 the CT of Doe^Peter, 5 slices. DICOMDIR-nopatient's PATIENT records have an
// invalid type and its root offset points at an IMAGE record (pydicom refuses it).
// DICOMDIR-nooffset's last record claims 24 bytes more than the file holds (its elements were
// deleted without fixing the item's length): pydicom reads the elements that are there, and so
// does vistf, with a warning (GDCM's reader aborted on it).
TEST(Dicomdir, PydicomsTestDiscsListAsPydicomReadsThem) {
    REQUIRE_PYDICOM();
    const auto cut = io::list_dicomdir(kPydicomDirs / "DICOMDIR-nooffset");
    ASSERT_EQ(cut.warnings.size(), 1u);
    EXPECT_NE(cut.warnings[0].find("DICOMDIR-nooffset: 1 of its 52 directory records run past"), std::string::npos) << cut.warnings[0];
    for (const char* f : {"DICOMDIR", "DICOMDIR-bigEnd", "DICOMDIR-implicit", "DICOMDIR-reordered", "DICOMDIR-nopatient", "DICOMDIR-nooffset"}) {
        SCOPED_TRACE(f);
        const auto l = io::list_dicomdir(kPydicomDirs / f);
        const bool nopatient = std::string(f) == "DICOMDIR-nopatient";  // its PATIENT records have an invalid type
        ASSERT_EQ(l.patients.size(), nopatient ? 1u : 2u);
        if (!nopatient) {
            EXPECT_EQ(l.patients[0].name, "Doe^Archibald");
            EXPECT_EQ(l.patients[1].id, "98890234");
        }
        EXPECT_EQ(l.studies.size(), 6u);
        ASSERT_EQ(l.series.size(), 13u);
        EXPECT_EQ(l.series[3].uid, "1.3.6.1.4.1.5962.1.1.0.0.0.1196530851.28319.0.2");
        EXPECT_EQ(l.series[3].dims, (std::array<std::int64_t, 3>{16, 16, 4}));
        EXPECT_EQ(l.series[12].dims, (std::array<std::int64_t, 3>{16, 16, 7}));
        for (const auto& s : l.series) EXPECT_EQ(s.missing, 0u) << s.uid;
        EXPECT_EQ(l.warnings.empty(), !nopatient && std::string(f) != "DICOMDIR-nooffset");
    }
    const auto tiny = io::list_dicomdir(kPydicomDirs / "TINY_ALPHA/DICOMDIR");
    ASSERT_EQ(tiny.series.size(), 1u);
    EXPECT_EQ(tiny.patients[0].name, "Citizen^Jan");
    EXPECT_EQ(tiny.series[0].files.size(), 50u);
    EXPECT_EQ(tiny.series[0].missing, 0u);
    EXPECT_TRUE(io::list_dicomdir(kPydicomDirs / "DICOMDIR-empty.dcm").series.empty());

    io::ReadOptions o;
    o.series = "6";
    const Volume ct = io::read_volume(kPydicomDirs / "DICOMDIR", o);
    EXPECT_EQ(ct.dims, (std::array<std::size_t, 3>{16, 16, 5}));
    EXPECT_EQ(ct.modality, "CT");
    o.series = "1.3.6.1.4.1.5962.1.1.0.0.0.1196533885.18148.0.118";  // MR700: 7 slices
    EXPECT_EQ(io::read_volume(kPydicomDirs / "DICOMDIR-reordered", o).dims, (std::array<std::size_t, 3>{16, 16, 7}));
}

// An index cut anywhere lists the records before the cut, with a warning, or says where it
// ends; it never throws anything but InputError, and names the file.
TEST(Dicomdir, AnIndexCutShortListsWhatIsThereOrSaysWhy) {
    const fs::path whole = test::corpus("good/dicomdir/DICOMDIR");
    const auto bytes = io::read_file(whole);
    std::size_t listed = 0, refused = 0;
    for (std::size_t keep = 0; keep < bytes.size(); keep += 7) {
        const fs::path disc = disc_with(whole);
        {
            std::FILE* f = std::fopen((disc / "DICOMDIR").c_str(), "wb");
            ASSERT_TRUE(f);
            std::fwrite(bytes.data(), 1, keep, f);
            std::fclose(f);
        }
        try {
            const auto l = io::list_dicomdir(disc / "DICOMDIR");
            ++listed;
            EXPECT_LE(l.series.size(), 2u);
            if (l.series.size() < 2) EXPECT_FALSE(l.warnings.empty()) << "cut at " << keep << " without a warning";
        } catch (const InputError& e) {
            ++refused;
            EXPECT_NE(std::string(e.what()).find((disc / "DICOMDIR").string()), std::string::npos) << e.what();
        }
        fs::remove_all(disc);
    }
    EXPECT_GT(listed, 0u);   // cuts inside the records list those before
    EXPECT_GT(refused, 0u);  // cuts before the record sequence say so
}

// A file meta group (explicit VR little endian) of a DICOMDIR in transfer syntax `ts`.
std::string meta_group(const std::string& ts) {
    auto element = [](std::uint16_t element, std::string value) {
        if (value.size() % 2) value += '\0';
        std::string e = {'\x02', '\0', static_cast<char>(element & 0xff), static_cast<char>(element >> 8), 'U', 'I',
                         static_cast<char>(value.size()), '\0'};
        return e + value;
    };
    return std::string(128, '\0') + "DICM" + element(0x0002, "1.2.840.10008.1.3.10") + element(0x0010, ts);
}

TEST(Dicomdir, ADeflatedOrNonDicomIndexIsRefusedByName) {
    const fs::path file = test::scratch_dir() / "DICOMDIR";
    auto error_listing = [&](const std::string& content) -> std::string {
        std::FILE* f = std::fopen(file.c_str(), "wb");
        std::fwrite(content.data(), 1, content.size(), f);
        std::fclose(f);
        try {
            io::list_dicomdir(file);
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
            return e.what();
        }
        return "(listed)";
    };
    EXPECT_NE(error_listing(meta_group("1.2.840.10008.1.2.1.99") + std::string(64, '\0')).find("deflated"), std::string::npos);
    EXPECT_NE(error_listing(meta_group("1.2.840.10008.1.2.1")).find("without a Directory Record Sequence"), std::string::npos);
    EXPECT_NE(error_listing(meta_group("1.2.840.10008.1.2.1").substr(0, 150)).find("runs past the end of the file"), std::string::npos);
    EXPECT_NE(error_listing(std::string(200, 'x')).find("not a DICOM file"), std::string::npos);
    // A sequence that nests deeper than any real one (and would overflow a recursive reader).
    std::string deep;
    for (int i = 0; i < 5000; ++i) deep += std::string("\x04\0\x20\x12SQ\0\0\xff\xff\xff\xff\xfe\xff\0\xe0\xff\xff\xff\xff", 20);
    EXPECT_EQ(error_listing(meta_group("1.2.840.10008.1.2.1") + deep), "(listed)");
    const auto l = io::list_dicomdir(file);
    EXPECT_TRUE(l.series.empty());
    ASSERT_FALSE(l.warnings.empty());
    EXPECT_NE(l.warnings[0].find("cut short by the end of the file"), std::string::npos) << l.warnings[0];
}
