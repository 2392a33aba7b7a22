// DICOMDIR (PS3.10 §8.6, PS3.3 F.3): the Directory Record Sequence (0004,1220), each item a
// record whose Offset of the Next Directory Record (0004,1400) and Offset of Referenced
// Lower-Level Directory Entity (0004,1420) are byte offsets, from the file's first byte, of
// other records' items. Records are linked by those offsets, not by their order: a DICOMDIR
// may list an IMAGE before its PATIENT. Where the offsets do not land on the items (or are
// missing), the records are nested by their order and types, with a warning.
#include "engine/io/dicomdir.hpp"

#include <algorithm>
#include <cstring>
#include <map>
#include <set>
#include <unordered_map>

#include <gdcmDataSet.h>
#include <gdcmExplicitDataElement.h>
#include <gdcmImplicitDataElement.h>
#include <gdcmMediaStorage.h>
#include <gdcmReader.h>
#include <gdcmScanner.h>
#include <gdcmSequenceOfItems.h>
#include <gdcmTag.h>

#include "engine/io/gdcm_child.hpp"
#include "engine/io/readers.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"

namespace vistf::io {

namespace {

namespace fs = std::filesystem;

constexpr std::string_view kDirectoryStorage = "1.2.840.10008.1.3.10";

const gdcm::Tag kRecordSequence(0x0004, 0x1220), kFirstRoot(0x0004, 0x1200), kNext(0x0004, 0x1400), kLower(0x0004, 0x1420),
    kInUse(0x0004, 0x1410), kRecordType(0x0004, 0x1430), kFileId(0x0004, 0x1500);
const gdcm::Tag kPatientName(0x0010, 0x0010), kPatientId(0x0010, 0x0020);
const gdcm::Tag kStudyUid(0x0020, 0x000d), kStudyId(0x0020, 0x0010), kStudyDate(0x0008, 0x0020), kStudyDescription(0x0008, 0x1030);
const gdcm::Tag kSeriesUid(0x0020, 0x000e), kModality(0x0008, 0x0060), kSeriesNumber(0x0020, 0x0011), kSeriesDescription(0x0008, 0x103e);
const gdcm::Tag kRows(0x0028, 0x0010), kColumns(0x0028, 0x0011), kFrames(0x0028, 0x0008);

// The value of a text element, without the padding (spaces, NULs) DICOM adds.
std::string text_of(const gdcm::DataSet& ds, const gdcm::Tag& t) {
    if (!ds.FindDataElement(t)) return "";
    const gdcm::ByteValue* bv = ds.GetDataElement(t).GetByteValue();
    if (!bv || !bv->GetPointer()) return "";
    std::string s(bv->GetPointer(), bv->GetLength());
    while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
    std::size_t start = 0;
    while (start < s.size() && s[start] == ' ') ++start;
    return s.substr(start);
}

// A binary value of N bytes (UL, US). GDCM holds binary values in native byte order, swapped
// on reading a big-endian data set.
template <class T>
std::optional<T> binary_of(const gdcm::DataSet& ds, const gdcm::Tag& t) {
    if (!ds.FindDataElement(t)) return std::nullopt;
    const gdcm::ByteValue* bv = ds.GetDataElement(t).GetByteValue();
    if (!bv || !bv->GetPointer() || bv->GetLength() != sizeof(T)) return std::nullopt;
    T v;
    std::memcpy(&v, bv->GetPointer(), sizeof v);
    return v;
}

struct Record {
    std::string type;  // PATIENT, STUDY, SERIES, IMAGE, RT DOSE, ...
    std::uint32_t next = 0, lower = 0;
    std::uint64_t offset = 0;  // of its item, from the file's first byte, when known
    bool in_use = true;
    const gdcm::DataSet* ds = nullptr;
};

// The records' tree: `roots` and each record's children, in their order.
struct Tree {
    std::vector<std::size_t> roots;
    std::vector<std::vector<std::size_t>> children;
};

int level_of(const std::string& type) { return type == "PATIENT" ? 0 : type == "STUDY" ? 1 : type == "SERIES" ? 2 : 3; }

// Nested by order and types: a record belongs to the nearest record before it of a higher level.
Tree tree_in_order(const std::vector<Record>& records) {
    Tree t;
    t.children.resize(records.size());
    std::vector<std::size_t> stack;
    for (std::size_t i = 0; i < records.size(); ++i) {
        const int level = level_of(records[i].type);
        while (!stack.empty() && level_of(records[stack.back()].type) >= level) stack.pop_back();
        (stack.empty() ? t.roots : t.children[stack.back()]).push_back(i);
        stack.push_back(i);
    }
    return t;
}

// Linked by offsets; nullopt when an offset lands on no record's item. `first_root`: (0004,1200).
// A record's children are the chain of next records from its lower one; the roots are the
// chain from `first_root`, and any record no other links to (with a warning: pydicom's
// DICOMDIR-nopatient points its root at an IMAGE). Each record has one parent, the first to
// claim it, so that offsets which loop cannot make the walk loop.
std::optional<Tree> tree_by_offsets(const std::vector<Record>& records, std::uint32_t first_root, std::vector<std::string>& warnings, const std::string& name) {
    std::unordered_map<std::uint64_t, std::size_t> at;
    for (std::size_t i = 0; i < records.size(); ++i) at[records[i].offset] = i;
    auto index = [&](std::uint32_t offset) -> std::optional<std::size_t> {
        const auto it = at.find(offset);
        return it == at.end() ? std::nullopt : std::optional(it->second);
    };
    for (const Record& r : records)
        for (std::uint32_t o : {r.next, r.lower})
            if (o != 0 && !index(o)) return std::nullopt;
    if (first_root != 0 && !index(first_root)) return std::nullopt;
    // The chain of siblings from `first`, each record once.
    auto chain = [&](std::size_t first) {
        std::vector<std::size_t> out;
        std::vector<bool> in(records.size(), false);
        for (std::optional<std::size_t> i = first; i && !in[*i]; i = records[*i].next ? index(records[*i].next) : std::nullopt) {
            in[*i] = true;
            out.push_back(*i);
        }
        return out;
    };
    Tree t;
    t.children.resize(records.size());
    std::vector<bool> has_parent(records.size(), false), is_root(records.size(), false);
    for (std::size_t i = 0; i < records.size(); ++i)
        if (records[i].lower)
            for (std::size_t j : chain(*index(records[i].lower)))
                if (!has_parent[j] && j != i) {
                    has_parent[j] = true;
                    t.children[i].push_back(j);
                }
    for (std::size_t j : chain(first_root ? *index(first_root) : 0))
        if (!has_parent[j]) {
            is_root[j] = true;
            t.roots.push_back(j);
        }
    std::size_t orphans = 0;
    for (std::size_t j = 0; j < records.size(); ++j)
        if (!has_parent[j] && !is_root[j]) {
            t.roots.push_back(j);
            ++orphans;
        }
    if (orphans)
        warnings.push_back(name + ": " + std::to_string(orphans) + " of its " + std::to_string(records.size()) +
                           " directory records are linked from no other record nor from the root's chain; they are read as top-level records");
    return t;
}

// ISO 9660 discs may change a name's case and append a version (";1") or a dot.
std::string normalized_name(std::string s) {
    if (const auto semi = s.rfind(';'); semi != std::string::npos && semi + 1 < s.size() &&
                                        std::all_of(s.begin() + static_cast<std::ptrdiff_t>(semi) + 1, s.end(), [](char c) { return c >= '0' && c <= '9'; }))
        s.erase(semi);
    while (!s.empty() && s.back() == '.') s.pop_back();
    return text::lower(s);
}

// Finds the file a Referenced File ID names under `root`: each component as given, else the
// one entry of its folder whose normalized name matches. Listings are cached per folder.
class FileFinder {
public:
    explicit FileFinder(fs::path root) : root_(std::move(root)) {}

    std::optional<fs::path> find(const std::vector<std::string>& components) {
        fs::path p = root_;
        std::error_code ec;
        for (const std::string& c : components) {
            if (c.empty() || c == "." || c == ".." || c.find('/') != std::string::npos || c.find('\0') != std::string::npos) return std::nullopt;
            if (fs::exists(p / c, ec)) {
                p /= c;
                continue;
            }
            const auto& names = listing(p);
            const auto it = names.find(normalized_name(c));
            if (it == names.end()) return std::nullopt;
            p /= it->second;
        }
        if (!fs::is_regular_file(p, ec)) return std::nullopt;
        return p;
    }

private:
    const std::map<std::string, std::string>& listing(const fs::path& dir) {
        auto [it, fresh] = cache_.try_emplace(dir.string());
        if (fresh) {
            std::error_code ec;
            for (fs::directory_iterator d(dir, ec), end; !ec && d != end; d.increment(ec))
                it->second.emplace(normalized_name(d->path().filename().string()), d->path().filename().string());
        }
        return it->second;
    }
    fs::path root_;
    std::map<std::string, std::map<std::string, std::string>> cache_;
};

// The records of the file at `path` as GDCM reads them (in the child).
DicomdirListing list_in_process(const fs::path& path, const Progress& progress) {
    const std::string name = path.string();
    gdcm::Reader reader;
    reader.SetFileName(name.c_str());
    if (!reader.Read()) throw InputError(name + ": GDCM cannot read this file as DICOM");
    const gdcm::File& file = reader.GetFile();
    gdcm::MediaStorage ms;
    ms.SetFromFile(file);
    if (ms != gdcm::MediaStorage::MediaStorageDirectoryStorage) throw InputError(name + ": not a DICOMDIR (its Media Storage SOP Class is not " + std::string(kDirectoryStorage) + ")");
    const gdcm::DataSet& ds = file.GetDataSet();
    DicomdirListing out;
    out.source = name;
    std::vector<Record> records;
    gdcm::SmartPointer<gdcm::SequenceOfItems> sq;
    if (ds.FindDataElement(kRecordSequence)) sq = ds.GetDataElement(kRecordSequence).GetValueAsSQ();
    if (!sq && ds.FindDataElement(kRecordSequence) && !ds.GetDataElement(kRecordSequence).IsEmpty())
        throw InputError(name + ": its Directory Record Sequence (0004,1220) cannot be read as a sequence");
    if (!ds.FindDataElement(kRecordSequence)) throw InputError(name + ": a DICOMDIR without a Directory Record Sequence (0004,1220)");
    const bool implicit = file.GetHeader().GetDataSetTransferSyntax().GetNegociatedType() == gdcm::TransferSyntax::Implicit;
    // Item offsets relative to the first item's, from each item's length as encoded.
    std::uint64_t relative = 0;
    for (gdcm::SequenceOfItems::SizeType i = 1; sq && i <= sq->GetNumberOfItems(); ++i) {
        const gdcm::Item& item = sq->GetItem(i);
        const gdcm::DataSet& r = item.GetNestedDataSet();
        Record rec;
        rec.type = text_of(r, kRecordType);
        rec.next = binary_of<std::uint32_t>(r, kNext).value_or(0);
        rec.lower = binary_of<std::uint32_t>(r, kLower).value_or(0);
        rec.in_use = binary_of<std::uint16_t>(r, kInUse).value_or(0xffff) != 0;
        rec.offset = relative;
        rec.ds = &r;
        records.push_back(rec);
        const gdcm::VL length = implicit ? item.GetLength<gdcm::ImplicitDataElement>() : item.GetLength<gdcm::ExplicitDataElement>();
        relative += length.IsUndefined() ? 0 : static_cast<std::uint64_t>(length);
    }
    // Every record but the root's first is some record's next or lower one, and the first
    // item is some record: the smallest offset named is the first item's.
    const std::uint32_t first_root = binary_of<std::uint32_t>(ds, kFirstRoot).value_or(0);
    std::uint64_t base = first_root ? first_root : ~0ull;
    for (const Record& r : records)
        for (std::uint32_t o : {r.next, r.lower})
            if (o) base = std::min<std::uint64_t>(base, o);
    std::optional<Tree> tree;
    if (base != ~0ull && !records.empty()) {
        for (Record& r : records) r.offset += base;
        tree = tree_by_offsets(records, first_root, out.warnings, name);
    }
    if (!tree) {
        if (records.size() > 1)
            out.warnings.push_back(name + ": its records' offsets do not point at its records; they are nested in the order they are stored");
        tree = tree_in_order(records);
    }

    // Patients, studies and series, depth first; placeholders for records outside them.
    struct FileRef {
        std::vector<std::string> components;
        std::int64_t rows = 0, columns = 0;  // from its record, for a file that is missing
    };
    std::vector<std::vector<FileRef>> refs;  // per series
    std::optional<std::size_t> placeholder_patient;
    std::set<std::string> odd_types;
    std::size_t files_outside = 0, inactive = 0;
    struct Context {
        std::optional<std::size_t> patient, study, series;
    };
    auto patient_for = [&](const Context& c) {
        if (c.patient) return *c.patient;
        if (!placeholder_patient) {
            placeholder_patient = out.patients.size();
            out.patients.push_back({});
        }
        return *placeholder_patient;
    };
    std::function<void(std::size_t, Context, int)> visit = [&](std::size_t i, Context c, int depth) {
        const Record& r = records[i];
        if (!r.in_use) {
            ++inactive;
            return;
        }
        if (depth > 32) throw InputError(name + ": its directory records nest more than 32 deep");
        const gdcm::DataSet& d = *r.ds;
        if (r.type == "PATIENT") {
            c = {out.patients.size(), std::nullopt, std::nullopt};
            out.patients.push_back({text_of(d, kPatientName), text_of(d, kPatientId)});
        } else if (r.type == "STUDY") {
            const std::size_t p = patient_for(c);
            c = {p, out.studies.size(), std::nullopt};
            out.studies.push_back({p, text_of(d, kStudyUid), text_of(d, kStudyId), text_of(d, kStudyDate), text_of(d, kStudyDescription)});
        } else if (r.type == "SERIES") {
            if (!c.study) {
                const std::size_t p = patient_for(c);
                c.study = out.studies.size();
                out.studies.push_back({p, "", "", "", ""});
            }
            c.series = out.series.size();
            DicomdirSeries series;
            series.study = *c.study;
            series.uid = text_of(d, kSeriesUid);
            series.modality = text_of(d, kModality);
            series.number = text_of(d, kSeriesNumber);
            series.description = text_of(d, kSeriesDescription);
            out.series.push_back(std::move(series));
            refs.emplace_back();
        } else if (d.FindDataElement(kFileId)) {
            if (!c.series) {
                ++files_outside;
            } else {
                FileRef ref;
                const std::string id = text_of(d, kFileId);
                for (const auto part : text::split(std::string_view(id), "\\")) ref.components.emplace_back(text::trim(part));
                ref.rows = binary_of<std::uint16_t>(d, kRows).value_or(0);
                ref.columns = binary_of<std::uint16_t>(d, kColumns).value_or(0);
                refs[*c.series].push_back(std::move(ref));
            }
        } else if (!tree->children[i].empty()) {
            odd_types.insert(r.type.empty() ? "(none)" : r.type);
        }
        for (std::size_t child : tree->children[i]) visit(child, c, depth + 1);
    };
    for (std::size_t root : tree->roots) visit(root, Context{}, 0);
    for (const auto& t : odd_types)
        out.warnings.push_back(name + ": a directory record of type \"" + t + "\" holds other records but is no PATIENT, STUDY or SERIES; "
                               "the records below it are listed as if it were not there");
    if (placeholder_patient) out.warnings.push_back(name + ": studies or series outside any PATIENT record are listed under an unnamed patient");
    if (files_outside) out.warnings.push_back(name + ": " + std::to_string(files_outside) + " file records outside any SERIES record are left out");
    if (inactive) out.warnings.push_back(name + ": " + std::to_string(inactive) + " inactive directory records (Record In-use Flag 0) are left out");
    progress.report("reading DICOMDIR " + name, 0.5);
    progress.throw_if_cancelled("reading DICOMDIR " + name);

    // The files, under the DICOMDIR's folder, and their sizes from their headers.
    const fs::path root = path.has_parent_path() ? path.parent_path() : fs::path(".");
    FileFinder finder(root);
    std::vector<std::vector<bool>> present(out.series.size());
    std::vector<std::string> existing;
    for (std::size_t s = 0; s < out.series.size(); ++s)
        for (const FileRef& ref : refs[s]) {
            const auto found = finder.find(ref.components);
            std::string joined;
            for (const auto& c : ref.components) joined += (joined.empty() ? "" : "/") + c;
            out.series[s].files.push_back(found ? found->string() : (root / joined).string());
            present[s].push_back(found.has_value());
            if (found) existing.push_back(found->string());
            else ++out.series[s].missing;
        }
    gdcm::Scanner scanner;
    for (const gdcm::Tag& t : {kRows, kColumns, kFrames}) scanner.AddTag(t);
    if (!existing.empty()) scanner.Scan(existing);
    auto number = [&](const std::string& f, const gdcm::Tag& t) -> std::int64_t {
        const char* v = scanner.GetValue(f.c_str(), t);
        const auto n = v ? text::parse_int(text::trim(v)) : std::nullopt;
        return n && *n > 0 ? *n : 0;
    };
    for (std::size_t s = 0; s < out.series.size(); ++s) {
        DicomdirSeries& series = out.series[s];
        for (std::size_t k = 0; k < series.files.size(); ++k) {
            const std::string& f = series.files[k];
            const std::int64_t rows = present[s][k] ? number(f, kRows) : refs[s][k].rows;
            const std::int64_t columns = present[s][k] ? number(f, kColumns) : refs[s][k].columns;
            if (rows <= 0 || columns <= 0) continue;  // no image, or a header that does not say
            if (series.dims[2] == 0) {
                series.dims[0] = columns;
                series.dims[1] = rows;
            } else if (series.dims[0] != columns || series.dims[1] != rows) {
                series.mixed_sizes = true;
            }
            series.dims[2] += present[s][k] ? std::max<std::int64_t>(1, number(f, kFrames)) : 1;
        }
    }
    return out;
}

void send_listing(int fd, const DicomdirListing& l) {
    write_string(fd, l.source);
    write_u64(fd, l.patients.size());
    for (const auto& p : l.patients) {
        write_string(fd, p.name);
        write_string(fd, p.id);
    }
    write_u64(fd, l.studies.size());
    for (const auto& s : l.studies) {
        write_u64(fd, s.patient);
        for (const std::string* t : {&s.uid, &s.id, &s.date, &s.description}) write_string(fd, *t);
    }
    write_u64(fd, l.series.size());
    for (const auto& s : l.series) {
        write_u64(fd, s.study);
        for (const std::string* t : {&s.uid, &s.modality, &s.number, &s.description}) write_string(fd, *t);
        write_u64(fd, s.files.size());
        for (const auto& f : s.files) write_string(fd, f);
        write_u64(fd, s.missing);
        for (std::int64_t d : s.dims) write_u64(fd, static_cast<std::uint64_t>(d));
        write_u64(fd, s.mixed_sizes);
    }
    write_u64(fd, l.warnings.size());
    for (const auto& w : l.warnings) write_string(fd, w);
}

DicomdirListing receive_listing(int fd, const std::string& name) {
    DicomdirListing l;
    // Counts are bounded by what the child could have written; a wrong one ends in a short read.
    auto count = [&] {
        const std::uint64_t n = read_u64(fd, name);
        if (n > (16u << 20)) throw InputError(name + ": reading the DICOM decoder's result failed (bad count)");
        return static_cast<std::size_t>(n);
    };
    l.source = read_string(fd, name);
    l.patients.resize(count());
    for (auto& p : l.patients) {
        p.name = read_string(fd, name);
        p.id = read_string(fd, name);
    }
    l.studies.resize(count());
    for (auto& s : l.studies) {
        s.patient = static_cast<std::size_t>(read_u64(fd, name));
        for (std::string* t : {&s.uid, &s.id, &s.date, &s.description}) *t = read_string(fd, name);
    }
    l.series.resize(count());
    for (auto& s : l.series) {
        s.study = static_cast<std::size_t>(read_u64(fd, name));
        for (std::string* t : {&s.uid, &s.modality, &s.number, &s.description}) *t = read_string(fd, name);
        s.files.resize(count());
        for (auto& f : s.files) f = read_string(fd, name);
        s.missing = static_cast<std::size_t>(read_u64(fd, name));
        for (std::int64_t& d : s.dims) d = static_cast<std::int64_t>(read_u64(fd, name));
        s.mixed_sizes = read_u64(fd, name) != 0;
    }
    l.warnings.resize(count());
    for (auto& w : l.warnings) w = read_string(fd, name);
    return l;
}

// The choices, one a line, for messages: "  N  UID  (CT, 4 images, ...)".
std::string choices(const DicomdirListing& l) {
    std::string s;
    for (std::size_t i = 0; i < l.series.size(); ++i)
        s += "\n  " + std::to_string(i + 1) + "  " + (l.series[i].uid.empty() ? "(no UID)" : l.series[i].uid) + "  (" + describe_series(l.series[i]) + ")";
    return s;
}

}  // namespace

bool is_dicomdir(ByteView b) {
    // The file meta group is explicit VR little endian (PS3.10 §7.1) and comes first.
    if (b.size() < 132 || std::memcmp(b.data() + 128, "DICM", 4) != 0) return false;
    for (std::size_t at = 132; at + 8 <= b.size();) {
        const auto u8 = [&](std::size_t i) { return static_cast<unsigned>(b[i]); };
        const unsigned group = u8(at) | u8(at + 1) << 8, element = u8(at + 2) | u8(at + 3) << 8;
        if (group != 0x0002) return false;
        const char vr[2] = {static_cast<char>(b[at + 4]), static_cast<char>(b[at + 5])};
        const bool long_form = std::string_view(vr, 2) == "OB" || std::string_view(vr, 2) == "OW" || std::string_view(vr, 2) == "UN" ||
                               std::string_view(vr, 2) == "SQ" || std::string_view(vr, 2) == "UT" || std::string_view(vr, 2) == "OF";
        std::size_t length, value;
        if (long_form) {
            if (at + 12 > b.size()) return false;
            length = u8(at + 8) | u8(at + 9) << 8 | u8(at + 10) << 16 | static_cast<std::size_t>(u8(at + 11)) << 24;
            value = at + 12;
        } else {
            length = u8(at + 6) | u8(at + 7) << 8;
            value = at + 8;
        }
        if (length > b.size() - value) return false;
        if (element == 0x0002) {
            std::string uid(reinterpret_cast<const char*>(b.data() + value), length);
            while (!uid.empty() && (uid.back() == '\0' || uid.back() == ' ')) uid.pop_back();
            return uid == kDirectoryStorage;
        }
        at = value + length;
    }
    return false;
}

std::optional<fs::path> dicomdir_at(const fs::path& path) {
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
        for (fs::directory_iterator d(path, ec), end; !ec && d != end; d.increment(ec))
            if (text::lower(d->path().filename().string()) == "dicomdir" && d->is_regular_file(ec)) return d->path();
        return std::nullopt;
    }
    if (!fs::is_regular_file(path, ec)) return std::nullopt;
    // The file meta group: a few hundred bytes; 4 KiB holds any real one.
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return std::nullopt;
    Bytes head(4096);
    head.resize(std::fread(head.data(), 1, head.size(), f));
    std::fclose(f);
    return is_dicomdir(head) ? std::optional(path) : std::nullopt;
}

DicomdirListing list_dicomdir(const fs::path& dicomdir, const Progress& progress, const std::function<void(std::string_view)>& decoder_log) {
    const std::string name = dicomdir.string();
    std::error_code ec;
    if (!fs::is_regular_file(dicomdir, ec)) throw InputError(name + ": no such file");
    DicomdirListing listing;
    run_in_gdcm_child(
        name, decode_budget({name}), progress, decoder_log, [&](int fd) { send_listing(fd, list_in_process(dicomdir, progress)); },
        [&](int fd) { listing = receive_listing(fd, name); });
    return listing;
}

std::size_t select_series(const DicomdirListing& l, std::string_view selector) {
    const std::string name = l.source;
    const std::string how = "; pick one with --series N (1.." + std::to_string(l.series.size()) + ") or --series UID:" + choices(l);
    if (l.series.empty()) throw InputError(name + ": the DICOMDIR lists no series");
    const std::string_view sel = text::trim(selector);
    if (sel.empty()) {
        if (l.series.size() == 1) return 0;
        throw InputError(name + ": the DICOMDIR lists " + std::to_string(l.series.size()) + " series" + how);
    }
    if (std::all_of(sel.begin(), sel.end(), [](char c) { return c >= '0' && c <= '9'; })) {
        const auto n = text::parse_int(sel);
        if (n && *n >= 1 && *n <= static_cast<std::int64_t>(l.series.size())) return static_cast<std::size_t>(*n - 1);
        throw InputError(name + ": --series " + std::string(sel) + " is not one of its " + std::to_string(l.series.size()) + " series" + how);
    }
    for (std::size_t i = 0; i < l.series.size(); ++i)
        if (l.series[i].uid == sel) return i;
    throw InputError(name + ": --series " + std::string(sel) + " names no series in it" + how);
}

Volume read_dicomdir_series(const fs::path& dicomdir, std::string_view selector, const Progress& progress, std::int64_t frame,
                            const std::function<void(std::string_view)>& decoder_log) {
    const DicomdirListing l = list_dicomdir(dicomdir, progress, decoder_log);
    const std::size_t i = select_series(l, selector);
    const DicomdirSeries& s = l.series[i];
    const std::string name = l.source + " series " + std::to_string(i + 1);
    if (s.files.empty()) throw InputError(name + " (" + s.uid + "): names no files");
    if (s.missing) {
        const auto first = std::find_if(s.files.begin(), s.files.end(), [](const std::string& f) {
            std::error_code ec;
            return !fs::is_regular_file(f, ec);
        });
        throw InputError(name + " (" + s.uid + "): " + std::to_string(s.missing) + " of the " + std::to_string(s.files.size()) +
                         " files it names are not on the disc (" + (first != s.files.end() ? *first : s.files.front()) + ")");
    }
    Volume v = read_dicom_files(name, s.files, progress, frame, decoder_log);
    v.warnings.insert(v.warnings.begin(), l.warnings.begin(), l.warnings.end());
    return v;
}

std::string describe_series(const DicomdirSeries& s) {
    std::string d = s.modality.empty() ? "no modality" : s.modality;
    if (!s.number.empty()) d += ", series " + s.number;
    d += ", " + std::to_string(s.files.size()) + (s.files.size() == 1 ? " file" : " files");
    if (s.mixed_sizes) d += ", images of different sizes (" + std::to_string(s.dims[0]) + " x " + std::to_string(s.dims[1]) + " first)";
    else if (s.dims[2] > 0) d += ", " + std::to_string(s.dims[0]) + " x " + std::to_string(s.dims[1]) + " x " + std::to_string(s.dims[2]);
    if (s.missing) d += ", " + std::to_string(s.missing) + " missing";
    return d;
}

}  // namespace vistf::io
