// DICOMDIR: the corpus' disc (tests/corpus/good/dicomdir, make_corpus.py: two series, the
// fixture and the fixture + 1000, named in upper case and stored in lower case), the fuzzer's
// seeds (the same index stored otherwise), and pydicom's test DICOMDIRs (python3-pydicom), whose
// expected listing is pydicom's own reading of them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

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
    EXPECT_NE(l.warnings[0].find("has no offsets"), std::string::npos) << l.warnings[0];  // they are all 0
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
    // MR700's 7 slices lie in 7 orientations (pydicom: a different Image Orientation each): a
    // radial series, not one grid; stacking them gave a 16 x 16 x 7 volume at a median spacing.
    o.series = "1.3.6.1.4.1.5962.1.1.0.0.0.1196533885.18148.0.118";
    try {
        io::read_volume(kPydicomDirs / "DICOMDIR-reordered", o);
        ADD_FAILURE() << "a radial series read as one volume";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("different orientations"), std::string::npos) << e.what();
    }
    // Series 4's slices sit at z -99.5, 103, 104.3, 105.5 (pydicom): the gap is named, and what it does.
    o.series = "4";
    const Volume gap = io::read_volume(kPydicomDirs / "DICOMDIR", o);
    ASSERT_FALSE(gap.warnings.empty());
    const std::string& w = gap.warnings.back();
    EXPECT_NE(w.find("varies: 202.5 mm between"), std::string::npos) << w;
    EXPECT_NE(w.find("distances across that step are wrong"), std::string::npos) << w;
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
    EXPECT_NE(l.warnings[0].find("nests sequences more than 32 deep"), std::string::npos) << l.warnings[0];
    for (const auto& w : l.warnings) EXPECT_EQ(w.find("end of the file"), std::string::npos) << w;
}

// Synthetic indexes, built byte by byte: explicit VR little endian, items of defined length.
namespace {

std::string le16(std::uint16_t v) { return {static_cast<char>(v & 0xff), static_cast<char>(v >> 8)}; }
std::string le32(std::uint32_t v) { return le16(static_cast<std::uint16_t>(v & 0xffff)) + le16(static_cast<std::uint16_t>(v >> 16)); }
// One element with a short (16-bit) length, its value padded to an even size with `pad`.
std::string short_element(std::uint16_t group, std::uint16_t element, const char* vr, std::string value, char pad = ' ') {
    if (value.size() % 2) value += pad;
    return le16(group) + le16(element) + vr + le16(static_cast<std::uint16_t>(value.size())) + value;
}

// A directory record: its type, the records its Offset of the Next Directory Record and of the
// Referenced Lower-Level Directory Entity point at (indices into the index's records; -1: 0),
// and the Referenced File ID it names ("": none).
struct SyntheticRecord {
    std::string type;
    int next = -1, lower = -1;
    std::string file;
};

// A DICOMDIR of `records`, in their order, whose root is records[first_root]; without
// `offsets`, the offset elements (0004,1200), (0004,1400) and (0004,1420) are left out.
std::string index_of(const std::vector<SyntheticRecord>& records, int first_root = 0, bool offsets = true) {
    auto item = [&](const SyntheticRecord& r, const std::vector<std::uint32_t>& at) {
        auto offset_of = [&](int i) { return le32(i < 0 || at.empty() ? 0 : at[static_cast<std::size_t>(i)]); };
        std::string body;
        if (offsets) body += short_element(0x0004, 0x1400, "UL", offset_of(r.next));
        body += short_element(0x0004, 0x1410, "US", le16(0xffff));
        if (offsets) body += short_element(0x0004, 0x1420, "UL", offset_of(r.lower));
        body += short_element(0x0004, 0x1430, "CS", r.type);
        if (!r.file.empty()) body += short_element(0x0004, 0x1500, "CS", r.file);
        return le16(0xfffe) + le16(0xe000) + le32(static_cast<std::uint32_t>(body.size())) + body;
    };
    const std::string meta = meta_group("1.2.840.10008.1.2.1");
    auto encode = [&](const std::vector<std::uint32_t>& at) {
        std::string items;
        for (const auto& r : records) items += item(r, at);
        std::string root = offsets ? short_element(0x0004, 0x1200, "UL", le32(at.empty() ? 0 : at[static_cast<std::size_t>(first_root)])) : "";
        return meta + root + le16(0x0004) + le16(0x1220) + "SQ" + le16(0) + le32(static_cast<std::uint32_t>(items.size())) + items;
    };
    // The offsets' values do not change the layout: find where each item lands, then fill them in.
    std::vector<std::uint32_t> at;
    std::size_t items = 0;
    for (const auto& r : records) items += item(r, {}).size();
    for (std::size_t position = encode({}).size() - items; const auto& r : records) {
        at.push_back(static_cast<std::uint32_t>(position));
        position += item(r, {}).size();
    }
    return encode(at);
}

void write_file(const fs::path& p, const std::string& bytes) {
    std::FILE* f = std::fopen(p.c_str(), "wb");
    ASSERT_TRUE(f) << p;
    std::fwrite(bytes.data(), 1, bytes.size(), f);
    std::fclose(f);
}

// PATIENT > STUDY > SERIES, records 0, 1 and 2; the SERIES' lower record is record 3.
std::vector<SyntheticRecord> one_series() { return {{"PATIENT", -1, 1, ""}, {"STUDY", -1, 2, ""}, {"SERIES", -1, 3, ""}}; }

bool any_warning_has(const io::DicomdirListing& l, const std::string& text) {
    return std::any_of(l.warnings.begin(), l.warnings.end(), [&](const std::string& w) { return w.find(text) != std::string::npos; });
}

}  // namespace

// 20,000 SERIES records chained by their next offsets, each of whose lower offsets points at
// the first of them (the old linking walked the whole chain once per record: 4e8 steps, 15 s).
// Each record is linked once, by its first parent: the STUDY.
TEST(Dicomdir, ManyRecordsPointingAtOneChainAreLinkedOnce) {
    constexpr int kSeries = 20000;
    std::vector<SyntheticRecord> records = {{"PATIENT", -1, 1, ""}, {"STUDY", -1, 2, ""}};
    for (int i = 0; i < kSeries; ++i) records.push_back({"SERIES", i + 1 < kSeries ? 2 + i + 1 : -1, 2, ""});
    const fs::path file = test::scratch_dir() / "DICOMDIR";
    write_file(file, index_of(records));
    const auto l = io::list_dicomdir(file);
    ASSERT_EQ(l.patients.size(), 1u);
    ASSERT_EQ(l.studies.size(), 1u);
    ASSERT_EQ(l.series.size(), static_cast<std::size_t>(kSeries));
    EXPECT_TRUE(std::all_of(l.series.begin(), l.series.end(), [](const auto& s) { return s.study == 0 && s.files.empty(); }));
    EXPECT_TRUE(l.warnings.empty()) << l.warnings[0];
}

// Offsets that loop: the root's chain (PATIENT a -> b -> a) and a series' files (a -> b -> a)
// list each record once; two records whose lower offsets point at each other, which no root
// reaches, are left out with a warning.
TEST(Dicomdir, OffsetsThatLoopListEachRecordOnceAndSayWhatTheyLeaveOut) {
    std::vector<SyntheticRecord> records = one_series();
    records[0].next = 5;
    records.push_back({"IMAGE", 4, -1, "A"});   // 3
    records.push_back({"IMAGE", 3, -1, "B"});   // 4
    records.push_back({"PATIENT", 0, -1, ""});  // 5
    records.push_back({"SERIES", -1, 7, ""});   // 6: its lower record's lower record is itself
    records.push_back({"IMAGE", -1, 6, "C"});   // 7
    const fs::path file = test::scratch_dir() / "DICOMDIR";
    write_file(file, index_of(records));
    const auto l = io::list_dicomdir(file);
    ASSERT_EQ(l.patients.size(), 2u);
    ASSERT_EQ(l.series.size(), 1u);
    EXPECT_EQ(l.series[0].files.size(), 2u);
    ASSERT_EQ(l.warnings.size(), 1u);
    EXPECT_NE(l.warnings[0].find("2 of its 8 directory records"), std::string::npos) << l.warnings[0];
    EXPECT_NE(l.warnings[0].find("loop"), std::string::npos) << l.warnings[0];
}

// An index without offset elements at all nests its records in their order, and says it has none.
TEST(Dicomdir, AnIndexWithoutOffsetsSaysSo) {
    std::vector<SyntheticRecord> records = one_series();
    records.push_back({"IMAGE", -1, -1, "A"});
    const fs::path file = test::scratch_dir() / "DICOMDIR";
    write_file(file, index_of(records, 0, false));
    const auto l = io::list_dicomdir(file);
    ASSERT_EQ(l.series.size(), 1u);
    EXPECT_EQ(l.series[0].files.size(), 1u);
    ASSERT_EQ(l.warnings.size(), 1u);
    EXPECT_NE(l.warnings[0].find("has no offsets"), std::string::npos) << l.warnings[0];
    EXPECT_NE(l.warnings[0].find("nested in the order they are stored"), std::string::npos) << l.warnings[0];
}

// A file header (explicit VR little endian) of `elements`, after a file meta group.
std::string header_with(const std::string& elements) { return meta_group("1.2.840.10008.1.2.1") + elements; }
std::string size_elements(std::uint16_t rows, std::uint16_t columns) {
    return short_element(0x0028, 0x0010, "US", le16(rows)) + short_element(0x0028, 0x0011, "US", le16(columns));
}

// Two records name one file whose Number of Frames is 2^63 - 1: each file counts 2^20 frames
// at most, with a warning naming it, and the series' sum cannot overflow.
TEST(Dicomdir, AHugeNumberOfFramesIsBoundedWithAWarning) {
    const fs::path dir = test::scratch_dir();
    write_file(dir / "BIG", header_with(short_element(0x0028, 0x0008, "IS", "9223372036854775807") + size_elements(3, 4)));
    std::vector<SyntheticRecord> records = one_series();
    records.push_back({"IMAGE", 4, -1, "BIG"});
    records.push_back({"IMAGE", -1, -1, "BIG"});
    write_file(dir / "DICOMDIR", index_of(records));
    const auto l = io::list_dicomdir(dir / "DICOMDIR");
    ASSERT_EQ(l.series.size(), 1u);
    EXPECT_EQ(l.series[0].dims, (std::array<std::int64_t, 3>{4, 3, 2 << 20}));
    ASSERT_EQ(l.warnings.size(), 1u);
    EXPECT_NE(l.warnings[0].find((dir / "BIG").string()), std::string::npos) << l.warnings[0];
    EXPECT_NE(l.warnings[0].find("Number of Frames"), std::string::npos) << l.warnings[0];
}

// The headers are read 64 KiB first: a header whose Rows and Columns come after 100 KB of other
// elements is read further (up to 1 MiB), one whose come after 1.1 MB says no size.
TEST(Dicomdir, AHeaderLongerThanTheFirstReadStillGivesItsSize) {
    const fs::path dir = test::scratch_dir();
    auto long_element = [](std::size_t n) { return le16(0x0009) + le16(0x1001) + "OB" + le16(0) + le32(static_cast<std::uint32_t>(n)) + std::string(n, '\0'); };
    write_file(dir / "LONG", header_with(long_element(100000) + size_elements(3, 4)));
    write_file(dir / "HUGE", header_with(long_element(1100000) + size_elements(3, 4)));
    std::vector<SyntheticRecord> records = one_series();
    records.push_back({"IMAGE", -1, -1, "LONG"});
    records.push_back({"SERIES", -1, 5, ""});
    records.push_back({"IMAGE", -1, -1, "HUGE"});
    records[2].next = 4;
    write_file(dir / "DICOMDIR", index_of(records));
    const auto l = io::list_dicomdir(dir / "DICOMDIR");
    ASSERT_EQ(l.series.size(), 2u);
    EXPECT_EQ(l.series[0].dims, (std::array<std::int64_t, 3>{4, 3, 1}));
    EXPECT_EQ(l.series[1].dims, (std::array<std::int64_t, 3>{0, 0, 0}));
    EXPECT_EQ(l.series[1].missing, 0u);
}

// A file of the disc that is a link to a file outside the disc's folder is not read (it counts
// as missing, with a warning); links inside the folder, and a link to the folder, are followed.
TEST(Dicomdir, AFileLinkedFromOutsideTheDiscIsNotRead) {
    const fs::path disc = disc_with(test::corpus("good/dicomdir/DICOMDIR"));
    const fs::path outside = disc.string() + "-outside";
    fs::remove_all(outside);
    fs::create_directories(outside);
    fs::rename(disc / "ser1/im2", outside / "im2");
    fs::create_symlink(outside / "im2", disc / "ser1/im2");
    fs::rename(disc / "ser2/im2", disc / "ser2/real2");
    fs::create_symlink("real2", disc / "ser2/im2");
    const fs::path link = disc.string() + "-link";
    fs::remove(link);
    fs::create_directory_symlink(disc, link);
    for (const fs::path& p : {disc, link}) {
        SCOPED_TRACE(p);
        const auto l = io::list_dicomdir(p / "DICOMDIR");
        ASSERT_EQ(l.series.size(), 2u);
        EXPECT_EQ(l.series[0].missing, 1u);
        EXPECT_EQ(l.series[1].missing, 0u);
        EXPECT_TRUE(any_warning_has(l, "outside")) << (l.warnings.empty() ? "(no warnings)" : l.warnings[0]);
    }
    EXPECT_NE(error_of(disc, "1").find("1 of the 2 files it names are not on the disc"), std::string::npos);
    fs::remove(link);
    fs::remove_all(outside);
}
