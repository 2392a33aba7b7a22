#include "engine/io/dicomdir_files.hpp"

#include <algorithm>
#include <cstdio>

#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"

namespace vistf::io::dicomdir {

namespace fs = std::filesystem;

namespace {

constexpr std::uint32_t kFrames = dicom::tag(0x0028, 0x0008);

// The name as an ISO 9660 disc may store it: without a version (";1"), trailing dots or case.
std::string normalized_name(std::string s) {
    if (const auto semi = s.rfind(';'); semi != std::string::npos && semi + 1 < s.size() &&
                                        std::all_of(s.begin() + static_cast<std::ptrdiff_t>(semi) + 1, s.end(), [](char c) { return c >= '0' && c <= '9'; }))
        s.erase(semi);
    while (!s.empty() && s.back() == '.') s.pop_back();
    return text::lower(s);
}

// `p` is `root` or lies below it (both canonical).
bool is_within(const fs::path& p, const fs::path& root) {
    return std::mismatch(root.begin(), root.end(), p.begin(), p.end()).first == root.end();
}

}  // namespace

std::optional<Bytes> read_head(const fs::path& path, std::size_t max_bytes) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return std::nullopt;
    Bytes head(max_bytes);
    head.resize(std::fread(head.data(), 1, head.size(), f));
    std::fclose(f);
    return head;
}

HeaderSize header_size(const fs::path& path) {
    // The elements up to Columns are a few hundred bytes in most files; a long private element
    // or sequence before them needs more, and 1 MiB bounds what one file's header costs.
    constexpr std::size_t kFirstRead = 64u << 10, kMostRead = 1u << 20;
    const std::string name = path.string();
    try {
        for (const std::size_t limit : {kFirstRead, kMostRead}) {
            const std::optional<Bytes> head = read_head(path, limit);
            if (!head) return {};
            const auto meta = dicom::read_meta(*head, name);
            const dicom::Syntax syntax = meta ? dicom::syntax_of(*meta, name) : dicom::Syntax{false, false};  // no preamble: bare implicit VR
            const std::size_t start = meta ? meta->data_set : 0;
            const dicom::Walk w = dicom::walk(ByteView(*head).subspan(start), start, syntax, kColumns);
            // Cut by the end of what was read (the file goes on), before Columns: read further.
            if (w.cut == dicom::Cut::at_end && head->size() == limit && limit != kMostRead) continue;
            auto u16 = [&](std::uint32_t t) -> std::int64_t {
                const dicom::Element* e = dicom::find(w.elements, t);
                return e ? dicom::u16(e->value, syntax).value_or(0) : 0;
            };
            HeaderSize h{u16(kColumns), u16(kRows), 0, 0};
            if (const dicom::Element* e = dicom::find(w.elements, kFrames)) {
                const auto n = text::parse_int(dicom::text(e->value));
                h.stated_frames = n && *n > 0 ? *n : 0;
                h.frames = std::min(h.stated_frames, kMaxFramesPerFile);
            }
            return h;
        }
        return {};
    } catch (const InputError&) {  // a meta group cut short, or a deflated data set
        return {};
    }
}

FileFinder::FileFinder(fs::path root) : root_(std::move(root)) {
    std::error_code ec;
    real_root_ = fs::weakly_canonical(root_, ec);
    if (ec) real_root_ = fs::absolute(root_, ec);
}

FileFinder::Found FileFinder::find(const std::vector<std::string>& components) {
    fs::path p = root_;
    std::error_code ec;
    for (const std::string& c : components) {
        if (c.empty() || c == "." || c == ".." || c.find('/') != std::string::npos || c.find('\0') != std::string::npos) return {};
        if (fs::exists(p / c, ec)) {
            p /= c;
            continue;
        }
        const auto& names = listing(p);
        const auto it = names.find(normalized_name(c));
        if (it == names.end()) return {};
        p /= it->second;
    }
    if (!fs::is_regular_file(p, ec)) return {};
    // A link (the file's, or a folder's on the way) may lead off the disc: to a file the
    // index's author chose, which is no file of the disc's.
    const fs::path real = fs::weakly_canonical(p, ec);
    if (ec || !is_within(real, real_root_)) return {std::nullopt, true};
    return {p, false};
}

const std::map<std::string, std::string>& FileFinder::listing(const fs::path& dir) {
    auto [it, fresh] = cache_.try_emplace(dir.string());
    if (fresh) {
        std::error_code ec;
        for (fs::directory_iterator d(dir, ec), end; !ec && d != end; d.increment(ec))
            it->second.emplace(normalized_name(d->path().filename().string()), d->path().filename().string());
    }
    return it->second;
}

}  // namespace vistf::io::dicomdir
