// DICOMDIR (PS3.10 §8.6, PS3.3 F.3): the Directory Record Sequence (0004,1220), each item a
// record whose Offset of the Next Directory Record (0004,1400) and Offset of Referenced
// Lower-Level Directory Entity (0004,1420) are byte offsets, from the file's first byte, of
// other records' items. Records are linked by those offsets, not by their order: a DICOMDIR
// may list an IMAGE before its PATIENT. Where the offsets do not land on the items (or are
// missing), the records are nested by their order and types, with a warning. The tree is
// dicomdir_tree.hpp's; finding the files and reading their headers, dicomdir_files.hpp's.
#include "engine/io/dicomdir.hpp"

#include <algorithm>
#include <limits>
#include <set>

#include "engine/io/dicom_elements.hpp"
#include "engine/io/dicomdir_files.hpp"
#include "engine/io/dicomdir_tree.hpp"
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
using dicomdir::kColumns;
using dicomdir::kRows;

struct Record {
    std::string type;  // PATIENT, STUDY, SERIES, IMAGE, RT DOSE, ...
    dicomdir::RecordLink link;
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

const std::string kTooDeep = "nests sequences more than " + std::to_string(dicom::kMaxNesting) + " deep";

// The index's directory records, in the order they are stored, and its root's offset (0 where
// it has none). A record that runs past the end of the file (pydicom's DICOMDIR-nooffset), or
// nests too deep, keeps the elements before.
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
        if (top.cut == dicom::Cut::too_deep) throw InputError(name + ": its data set " + kTooDeep + " before the Directory Record Sequence (0004,1220)");
        if (top.cut == dicom::Cut::at_end)
            throw InputError(name + ": its data set runs past the end of the file before the Directory Record Sequence (0004,1220)");
        throw InputError(name + ": a DICOMDIR without a Directory Record Sequence (0004,1220)");
    }
    first_root = [&] {
        const dicom::Element* e = dicom::find(top.elements, kFirstRoot);
        return e ? dicom::u32(e->value, syntax).value_or(0) : 0;
    }();
    const std::size_t sequence_value = static_cast<std::size_t>(sequence->value.data() - file.data());
    std::vector<Record> records;
    std::size_t cut = 0, too_deep = 0;
    for (const dicom::Item& item : dicom::items_of(sequence->value, sequence_value, syntax)) {
        const std::size_t item_data = static_cast<std::size_t>(item.data_set.data() - file.data());
        dicom::Walk w = dicom::walk(item.data_set, item_data, syntax);
        Record r;
        r.elements = std::move(w.elements);
        r.syntax = syntax;
        r.type = r.text(kRecordType);
        r.link = {dicomdir::record_level(r.type), r.u32(kNext).value_or(0), r.u32(kLower).value_or(0), item.offset};
        r.in_use = r.u16(kInUse).value_or(0xffff) != 0;
        records.push_back(std::move(r));
        if (item.cut == dicom::Cut::too_deep || w.cut == dicom::Cut::too_deep) ++too_deep;
        else if (item.cut != dicom::Cut::none || w.cut != dicom::Cut::none) ++cut;
    }
    const std::string count = std::to_string(records.size());
    if (top.cut != dicom::Cut::none && &top.elements.back() == sequence) {
        warnings.push_back(name + ": its Directory Record Sequence (0004,1220) " +
                           (top.cut == dicom::Cut::too_deep ? kTooDeep + ", deeper than is read" : std::string("is cut short by the end of the file")) +
                           "; the records before (" + count + ") are read");
        return records;
    }
    if (cut)
        warnings.push_back(name + ": " + std::to_string(cut) + " of its " + count +
                           " directory records run past their item or the file; the elements before the cut are read");
    if (too_deep)
        warnings.push_back(name + ": " + std::to_string(too_deep) + " of its " + count + " directory records " + kTooDeep + "; the elements before are read");
    return records;
}

// The records' tree: by their offsets, else (with a warning) by their order.
dicomdir::Tree tree_of(const std::vector<Record>& records, std::uint32_t first_root, const std::string& name, std::vector<std::string>& warnings) {
    std::vector<dicomdir::RecordLink> links;
    links.reserve(records.size());
    for (const Record& r : records) links.push_back(r.link);
    const bool linked = first_root != 0 || std::any_of(links.begin(), links.end(), [](const auto& l) { return l.next || l.lower; });
    if (linked)
        if (auto tree = dicomdir::tree_by_offsets(links, first_root, warnings, name)) return std::move(*tree);
    if (records.size() > 1)
        warnings.push_back(name +
                           (linked ? ": its records' offsets do not point at its records" : ": its Directory Record Sequence has no offsets (or only zero ones) to link its records") +
                           "; they are nested in the order they are stored");
    return dicomdir::tree_in_order(links);
}

// A file a series' record names: its Referenced File ID's components, and the Rows and
// Columns the record gives (for a file that is missing).
struct FileRef {
    std::vector<std::string> components;
    std::int64_t rows = 0, columns = 0;
};

// The patients, studies and series of `records`, depth first, with placeholders for records
// outside them; `refs` receives the files of each series.
void list_tree(const std::vector<Record>& records, const dicomdir::Tree& tree, DicomdirListing& out, std::vector<std::vector<FileRef>>& refs) {
    const std::string& name = out.source;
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
        } else if (!tree.children[i].empty()) {
            odd_types.insert(r.type.empty() ? "(none)" : r.type);
        }
        for (std::size_t child : tree.children[i]) visit(child, c, depth + 1);
    };
    for (std::size_t root : tree.roots) visit(root, Context{}, 0);
    for (const auto& t : odd_types)
        out.warnings.push_back(name + ": a directory record of type \"" + t + "\" holds other records but is no PATIENT, STUDY or SERIES; "
                               "the records below it are listed as if it were not there");
    if (placeholder_patient) out.warnings.push_back(name + ": studies or series outside any PATIENT record are listed under an unnamed patient");
    if (files_outside) out.warnings.push_back(name + ": " + std::to_string(files_outside) + " file records outside any SERIES record are left out");
    if (inactive) out.warnings.push_back(name + ": " + std::to_string(inactive) + " inactive directory records (Record In-use Flag 0) are left out");
}

// The series' files, found under `root`, and their sizes from their headers.
void add_files(DicomdirListing& out, const std::vector<std::vector<FileRef>>& refs, const fs::path& root, const Progress& progress) {
    const std::string& name = out.source;
    dicomdir::FileFinder finder(root);
    std::vector<std::vector<bool>> present(out.series.size());
    std::size_t outside = 0;
    std::string first_outside;
    for (std::size_t s = 0; s < out.series.size(); ++s)
        for (const FileRef& ref : refs[s]) {
            const auto found = finder.find(ref.components);
            std::string joined;
            for (const auto& c : ref.components) joined += (joined.empty() ? "" : "/") + c;
            out.series[s].files.push_back(found.path ? found.path->string() : (root / joined).string());
            present[s].push_back(found.path.has_value());
            if (!found.path) ++out.series[s].missing;
            if (found.outside && !outside++) first_outside = (root / joined).string();
        }
    if (outside)
        out.warnings.push_back(name + ": " + std::to_string(outside) + " of the files it names (" + first_outside +
                               (outside > 1 ? ", ..." : "") + ") are links to files outside its folder; they are not read, and count as missing");
    std::size_t total = 0, done = 0;
    for (const auto& series : out.series) total += series.files.size();
    std::set<std::string> clamped;
    for (std::size_t s = 0; s < out.series.size(); ++s) {
        DicomdirSeries& series = out.series[s];
        for (std::size_t k = 0; k < series.files.size(); ++k, ++done) {
            if (done % 64 == 0) {
                progress.report("reading the headers of the DICOMDIR's files", 0.5 + 0.5 * static_cast<double>(done) / static_cast<double>(total));
                progress.throw_if_cancelled("reading DICOMDIR " + name);
            }
            dicomdir::HeaderSize header{refs[s][k].columns, refs[s][k].rows, 1, 0};  // a missing file: what its record says, one frame
            if (present[s][k]) header = dicomdir::header_size(series.files[k]);
            if (header.rows <= 0 || header.columns <= 0) continue;  // no image, or a header that does not say
            if (header.stated_frames > header.frames && clamped.insert(series.files[k]).second)
                out.warnings.push_back(series.files[k] + ": its Number of Frames (0028,0008) is " + std::to_string(header.stated_frames) +
                                       ", more than a file holds; it counts as " + std::to_string(header.frames));
            if (series.dims[2] == 0) {
                series.dims[0] = header.columns;
                series.dims[1] = header.rows;
            } else if (series.dims[0] != header.columns || series.dims[1] != header.rows) {
                series.mixed_sizes = true;
            }
            // Saturated: each file counts kMaxFramesPerFile at most, but a sum must not overflow.
            constexpr std::int64_t kMost = std::numeric_limits<std::int64_t>::max();
            const std::int64_t frames = std::max<std::int64_t>(1, header.frames);
            series.dims[2] = series.dims[2] > kMost - frames ? kMost : series.dims[2] + frames;
        }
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
    const std::vector<Record> records = read_records(file, name, first_root, out.warnings);
    const dicomdir::Tree tree = tree_of(records, first_root, name, out.warnings);
    std::vector<std::vector<FileRef>> refs;  // per series
    list_tree(records, tree, out, refs);
    progress.report("reading DICOMDIR " + name, 0.5);
    progress.throw_if_cancelled("reading DICOMDIR " + name);
    add_files(out, refs, path.has_parent_path() ? path.parent_path() : fs::path("."), progress);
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
    const auto head = dicomdir::read_head(path, 4096);  // the file meta group: a few hundred bytes; 4 KiB holds any real one
    return head && is_dicomdir(*head) ? std::optional(path) : std::nullopt;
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
