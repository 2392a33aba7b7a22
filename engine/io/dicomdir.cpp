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

#include "engine/io/dicom_elements.hpp"
#include "engine/io/readers.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"

namespace vistf::io {

namespace {

namespace fs = std::filesystem;

constexpr std::string_view kDirectoryStorage = "1.2.840.10008.1.3.10";
// An index lists a few thousand records in a few MiB; a bigger "DICOMDIR" is no index.
constexpr std::uintmax_t kMaxIndexBytes = 256ull << 20;

using dicom::tag;
constexpr std::uint32_t kRecordSequence = tag(0x0004, 0x1220), kFirstRoot = tag(0x0004, 0x1200), kNext = tag(0x0004, 0x1400),
                        kLower = tag(0x0004, 0x1420), kInUse = tag(0x0004, 0x1410), kRecordType = tag(0x0004, 0x1430),
                        kFileId = tag(0x0004, 0x1500);
constexpr std::uint32_t kPatientName = tag(0x0010, 0x0010), kPatientId = tag(0x0010, 0x0020);
constexpr std::uint32_t kStudyUid = tag(0x0020, 0x000d), kStudyId = tag(0x0020, 0x0010), kStudyDate = tag(0x0008, 0x0020),
                        kStudyDescription = tag(0x0008, 0x1030);
constexpr std::uint32_t kSeriesUid = tag(0x0020, 0x000e), kModality = tag(0x0008, 0x0060), kSeriesNumber = tag(0x0020, 0x0011),
                        kSeriesDescription = tag(0x0008, 0x103e);
constexpr std::uint32_t kRows = tag(0x0028, 0x0010), kColumns = tag(0x0028, 0x0011), kFrames = tag(0x0028, 0x0008);

struct Record {
    std::string type;  // PATIENT, STUDY, SERIES, IMAGE, RT DOSE, ...
    std::uint32_t next = 0, lower = 0;
    std::uint64_t offset = 0;  // of its item, from the file's first byte
    bool in_use = true;
    std::vector<dicom::Element> elements;
    dicom::Syntax syntax;

    std::string text(std::uint32_t t) const {
        const dicom::Element* e = dicom::find(elements, t);
        return e ? dicom::text(e->value) : "";
    }
    std::optional<std::uint16_t> u16(std::uint32_t t) const {
        const dicom::Element* e = dicom::find(elements, t);
        return e ? dicom::u16(e->value, syntax) : std::nullopt;
    }
    std::optional<std::uint32_t> u32(std::uint32_t t) const {
        const dicom::Element* e = dicom::find(elements, t);
        return e ? dicom::u32(e->value, syntax) : std::nullopt;
    }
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

// The index's directory records, in the order they are stored. A record that runs past the
// end of the file (pydicom's DICOMDIR-nooffset) keeps the elements that are there.
std::vector<Record> read_records(ByteView file, const std::string& name, std::uint32_t& first_root, std::vector<std::string>& warnings) {
    const auto meta = dicom::read_meta(file, name);
    if (!meta) throw InputError(name + ": not a DICOM file (no \"DICM\" after its 128-byte preamble)");
    if (meta->media_storage_class != kDirectoryStorage)
        throw InputError(name + ": not a DICOMDIR (its Media Storage SOP Class is not " + std::string(kDirectoryStorage) + ")");
    const dicom::Syntax syntax = dicom::syntax_of(*meta, name);
    const ByteView data_set = file.subspan(meta->data_set);
    const dicom::Walk top = dicom::walk(data_set, meta->data_set, syntax, kRecordSequence);
    const dicom::Element* sequence = dicom::find(top.elements, kRecordSequence);
    if (!sequence) {
        if (top.truncated) throw InputError(name + ": its data set runs past the end of the file before the Directory Record Sequence (0004,1220)");
        throw InputError(name + ": a DICOMDIR without a Directory Record Sequence (0004,1220)");
    }
    first_root = [&] {
        const dicom::Element* e = dicom::find(top.elements, kFirstRoot);
        return e ? dicom::u32(e->value, syntax).value_or(0) : 0;
    }();
    const std::size_t sequence_value = static_cast<std::size_t>(sequence->value.data() - file.data());
    std::vector<Record> records;
    std::size_t cut = 0;
    for (const dicom::Item& item : dicom::items_of(sequence->value, sequence_value, syntax)) {
        const std::size_t item_data = static_cast<std::size_t>(item.data_set.data() - file.data());
        dicom::Walk w = dicom::walk(item.data_set, item_data, syntax);
        Record r;
        r.elements = std::move(w.elements);
        r.syntax = syntax;
        r.type = r.text(kRecordType);
        r.next = r.u32(kNext).value_or(0);
        r.lower = r.u32(kLower).value_or(0);
        r.in_use = r.u16(kInUse).value_or(0xffff) != 0;
        r.offset = item.offset;
        records.push_back(std::move(r));
        if (item.truncated || w.truncated) ++cut;
    }
    if (top.truncated && &top.elements.back() == sequence)
        warnings.push_back(name + ": its Directory Record Sequence (0004,1220) is cut short by the end of the file; the records before the cut (" +
                           std::to_string(records.size()) + ") are read");
    else if (cut)
        warnings.push_back(name + ": " + std::to_string(cut) + " of its " + std::to_string(records.size()) +
                           " directory records run past their item or the file; the elements before the cut are read");
    return records;
}

// Rows, columns and frames from the header of the file at `path`; zeros where it does not
// say or cannot be read. Only the elements up to Columns (0028,0011) are read.
std::array<std::int64_t, 3> header_size(const fs::path& path) {
    constexpr std::size_t kHead = 1u << 20;
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return {0, 0, 0};
    Bytes head(kHead);
    head.resize(std::fread(head.data(), 1, head.size(), f));
    std::fclose(f);
    try {
        const std::string name = path.string();
        const auto meta = dicom::read_meta(head, name);
        const dicom::Syntax syntax = meta ? dicom::syntax_of(*meta, name) : dicom::Syntax{false, false};  // no preamble: bare implicit VR
        const std::size_t start = meta ? meta->data_set : 0;
        const dicom::Walk w = dicom::walk(ByteView(head).subspan(start), start, syntax, kColumns);
        auto number = [&](std::uint32_t t) -> std::int64_t {
            const dicom::Element* e = dicom::find(w.elements, t);
            if (!e) return 0;
            if (t == kFrames) {
                const auto n = text::parse_int(dicom::text(e->value));
                return n && *n > 0 ? *n : 0;
            }
            return dicom::u16(e->value, syntax).value_or(0);
        };
        return {number(kColumns), number(kRows), number(kFrames)};
    } catch (const InputError&) {
        return {0, 0, 0};
    }
}

// What the index at `path` lists, and the sizes of the series its files hold.
DicomdirListing list_records(const fs::path& path, const Progress& progress) {
    const std::string name = path.string();
    std::error_code ec;
    const std::uintmax_t size = fs::file_size(path, ec);
    if (ec) throw InputError(name + ": cannot be read (" + ec.message() + ")");
    if (size > kMaxIndexBytes) throw InputError(name + ": " + std::to_string(size >> 20) + " MiB is no DICOMDIR index (those are a few MiB at most)");
    const Bytes file = read_file(path);
    DicomdirListing out;
    out.source = name;
    std::uint32_t first_root = 0;
    std::vector<Record> records = read_records(file, name, first_root, out.warnings);
    std::optional<Tree> tree;
    const bool linked = first_root != 0 || std::any_of(records.begin(), records.end(), [](const Record& r) { return r.next || r.lower; });
    if (linked) tree = tree_by_offsets(records, first_root, out.warnings, name);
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
        if (r.type == "PATIENT") {
            c = {out.patients.size(), std::nullopt, std::nullopt};
            out.patients.push_back({r.text(kPatientName), r.text(kPatientId)});
        } else if (r.type == "STUDY") {
            const std::size_t p = patient_for(c);
            c = {p, out.studies.size(), std::nullopt};
            out.studies.push_back({p, r.text(kStudyUid), r.text(kStudyId), r.text(kStudyDate), r.text(kStudyDescription)});
        } else if (r.type == "SERIES") {
            if (!c.study) {
                const std::size_t p = patient_for(c);
                c.study = out.studies.size();
                out.studies.push_back({p, "", "", "", ""});
            }
            c.series = out.series.size();
            DicomdirSeries series;
            series.study = *c.study;
            series.uid = r.text(kSeriesUid);
            series.modality = r.text(kModality);
            series.number = r.text(kSeriesNumber);
            series.description = r.text(kSeriesDescription);
            out.series.push_back(std::move(series));
            refs.emplace_back();
        } else if (dicom::find(r.elements, kFileId)) {
            if (!c.series) {
                ++files_outside;
            } else {
                FileRef ref;
                const std::string id = r.text(kFileId);
                for (const auto part : text::split(std::string_view(id), "\\")) ref.components.emplace_back(text::trim(part));
                ref.rows = r.u16(kRows).value_or(0);
                ref.columns = r.u16(kColumns).value_or(0);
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
    for (std::size_t s = 0; s < out.series.size(); ++s)
        for (const FileRef& ref : refs[s]) {
            const auto found = finder.find(ref.components);
            std::string joined;
            for (const auto& c : ref.components) joined += (joined.empty() ? "" : "/") + c;
            out.series[s].files.push_back(found ? found->string() : (root / joined).string());
            present[s].push_back(found.has_value());
            if (!found) ++out.series[s].missing;
        }
    std::size_t total = 0, done = 0;
    for (const auto& series : out.series) total += series.files.size();
    for (std::size_t s = 0; s < out.series.size(); ++s) {
        DicomdirSeries& series = out.series[s];
        for (std::size_t k = 0; k < series.files.size(); ++k, ++done) {
            if (done % 64 == 0) {
                progress.report("reading the headers of the DICOMDIR's files", 0.5 + 0.5 * static_cast<double>(done) / static_cast<double>(total));
                progress.throw_if_cancelled("reading DICOMDIR " + name);
            }
            const std::array<std::int64_t, 3> header = present[s][k] ? header_size(series.files[k]) : std::array<std::int64_t, 3>{0, 0, 0};
            const std::int64_t rows = present[s][k] ? header[1] : refs[s][k].rows;
            const std::int64_t columns = present[s][k] ? header[0] : refs[s][k].columns;
            if (rows <= 0 || columns <= 0) continue;  // no image, or a header that does not say
            if (series.dims[2] == 0) {
                series.dims[0] = columns;
                series.dims[1] = rows;
            } else if (series.dims[0] != columns || series.dims[1] != rows) {
                series.mixed_sizes = true;
            }
            series.dims[2] += present[s][k] ? std::max<std::int64_t>(1, header[2]) : 1;
        }
    }
    return out;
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
    try {
        const auto meta = dicom::read_meta(b, "");
        return meta && meta->media_storage_class == kDirectoryStorage;
    } catch (const InputError&) {  // a meta group cut short: not one we can read as an index
        return false;
    }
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

DicomdirListing list_dicomdir(const fs::path& dicomdir, const Progress& progress) {
    std::error_code ec;
    if (!fs::is_regular_file(dicomdir, ec)) throw InputError(dicomdir.string() + ": no such file");
    return list_records(dicomdir, progress);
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
    const DicomdirListing l = list_dicomdir(dicomdir, progress);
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
