#include "engine/io/dicom_elements.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>

#include "engine/util/errors.hpp"

namespace vistf::io::dicom {

namespace {

constexpr std::uint32_t kItem = tag(0xfffe, 0xe000), kItemEnd = tag(0xfffe, 0xe00d), kSequenceEnd = tag(0xfffe, 0xe0dd);

std::uint16_t read16(ByteView b, std::size_t at, bool big) { return big ? load_swapped<std::uint16_t>(&b[at]) : load_le<std::uint16_t>(&b[at]); }
std::uint32_t read32(ByteView b, std::size_t at, bool big) { return big ? load_swapped<std::uint32_t>(&b[at]) : load_le<std::uint32_t>(&b[at]); }

// VRs whose explicit form has two reserved bytes and a 32-bit length (PS3.5 §7.1.2).
bool long_form(std::string_view vr) {
    for (std::string_view v : {"OB", "OD", "OF", "OL", "OV", "OW", "SQ", "SV", "UC", "UN", "UR", "UT", "UV"})
        if (vr == v) return true;
    return false;
}

struct Header {
    std::uint32_t tag = 0;
    std::string vr;
    std::size_t value = 0;  // where its value starts
    std::uint32_t length = 0;
};

// The element header at `at`; nullopt when it does not fit or its VR is not two letters.
std::optional<Header> header_at(ByteView b, std::size_t at, Syntax s) {
    if (at > b.size() || b.size() - at < 8) return std::nullopt;
    Header h;
    h.tag = tag(read16(b, at, s.big_endian), read16(b, at + 2, s.big_endian));
    if (h.tag >> 16 == 0xfffe || !s.explicit_vr) {  // items and delimiters have no VR in either form
        h.length = read32(b, at + 4, s.big_endian);
        h.value = at + 8;
        return h;
    }
    const char c0 = static_cast<char>(b[at + 4]), c1 = static_cast<char>(b[at + 5]);
    if (c0 < 'A' || c0 > 'Z' || c1 < 'A' || c1 > 'Z') return std::nullopt;
    h.vr = {c0, c1};
    if (long_form(h.vr)) {
        if (b.size() - at < 12) return std::nullopt;
        h.length = read32(b, at + 8, s.big_endian);
        h.value = at + 12;
    } else {
        h.length = read16(b, at + 6, s.big_endian);
        h.value = at + 8;
    }
    return h;
}

// Each function below returns where what it reads ends, or nullopt with `why` set.
std::optional<std::size_t> end_of_items(ByteView b, std::size_t at, Syntax s, int depth, Cut& why);

std::optional<std::size_t> cut(Cut& why, Cut reason) {
    why = reason;
    return std::nullopt;
}

// Where the element whose header is `h` ends.
std::optional<std::size_t> value_end(ByteView b, const Header& h, Syntax s, int depth, Cut& why) {
    if (h.length == kUndefinedLength) return end_of_items(b, h.value, s, depth + 1, why);
    if (h.length > b.size() - h.value) return cut(why, Cut::at_end);
    return h.value + h.length;
}

// After the item delimiter that ends an undefined-length item's data set starting at `at`.
std::optional<std::size_t> end_of_data_set(ByteView b, std::size_t at, Syntax s, int depth, Cut& why) {
    if (depth > kMaxNesting) return cut(why, Cut::too_deep);
    for (;;) {
        const auto h = header_at(b, at, s);
        if (!h) return cut(why, Cut::at_end);
        if (h->tag == kItemEnd) return h->value;
        const auto end = value_end(b, *h, s, depth, why);
        if (!end) return std::nullopt;
        at = *end;
    }
}

// After the sequence delimiter that ends an undefined-length value (a sequence's items or
// encapsulated fragments) starting at `at`.
std::optional<std::size_t> end_of_items(ByteView b, std::size_t at, Syntax s, int depth, Cut& why) {
    if (depth > kMaxNesting) return cut(why, Cut::too_deep);
    for (;;) {
        const auto h = header_at(b, at, s);
        if (!h || (h->tag != kSequenceEnd && h->tag != kItem)) return cut(why, Cut::at_end);
        if (h->tag == kSequenceEnd) return h->value;
        const auto end = h->length == kUndefinedLength ? end_of_data_set(b, h->value, s, depth + 1, why) : value_end(b, *h, s, depth, why);
        if (!end) return std::nullopt;
        at = *end;
    }
}

}  // namespace

std::string tag_name(std::uint32_t t) {
    char s[16];
    std::snprintf(s, sizeof s, "(%04X,%04X)", t >> 16, t & 0xffff);
    return s;
}

std::optional<Meta> read_meta(ByteView b, const std::string& name) {
    if (b.size() < 132 || std::memcmp(b.data() + 128, "DICM", 4) != 0) return std::nullopt;
    Meta m;
    std::size_t at = 132;
    for (std::optional<Header> h; (h = header_at(b, at, Syntax{})) && h->tag >> 16 == 0x0002;) {
        if (h->length == kUndefinedLength || h->length > b.size() - h->value)
            throw InputError(name + ": its file meta element " + tag_name(h->tag) + " runs past the end of the file");
        const ByteView value = b.subspan(h->value, h->length);
        if (h->tag == tag(0x0002, 0x0002)) m.media_storage_class = text(value);
        if (h->tag == tag(0x0002, 0x0010)) m.transfer_syntax = text(value);
        at = h->value + h->length;
    }
    m.data_set = at;
    return m;
}

Syntax syntax_of(const Meta& meta, const std::string& name) {
    const std::string& ts = meta.transfer_syntax;
    if (ts == "1.2.840.10008.1.2") return {false, false};
    if (ts == "1.2.840.10008.1.2.2") return {true, true};
    if (ts == "1.2.840.10008.1.2.1.99") throw InputError(name + ": its data set is deflated (transfer syntax " + ts + "), which this index reader does not read");
    // Every other transfer syntax (the compressed ones included) encodes the data set in
    // explicit VR little endian; a file without one is read so too.
    return {true, false};
}

Walk walk(ByteView b, std::size_t base, Syntax s, std::uint32_t stop_after) {
    Walk w;
    for (std::size_t at = 0; at < b.size();) {
        const auto h = header_at(b, at, s);
        if (!h) {
            w.cut = Cut::at_end;
            break;
        }
        if (h->tag > stop_after) break;
        Cut why = Cut::none;
        const auto end = value_end(b, *h, s, 0, why);
        // A value that runs past the bytes keeps the part there is, and ends the walk.
        const std::size_t stop = end ? *end : b.size();
        const std::size_t value_size = h->length == kUndefinedLength ? (end ? stop - 8 - h->value : stop - h->value) : stop - h->value;
        w.elements.push_back({h->tag, h->vr, base + at, b.subspan(h->value, std::min(value_size, b.size() - h->value))});
        if (!end) {
            w.cut = why;
            break;
        }
        at = stop;
    }
    return w;
}

std::vector<Item> items_of(ByteView b, std::size_t base, Syntax s) {
    std::vector<Item> items;
    for (std::size_t at = 0; at < b.size();) {
        const auto h = header_at(b, at, s);
        if (!h || h->tag == kSequenceEnd) break;
        if (h->tag != kItem) {  // not an item: what follows cannot be read as items
            if (!items.empty()) items.back().cut = Cut::at_end;
            break;
        }
        Cut why = Cut::none;
        const auto end = h->length == kUndefinedLength ? end_of_data_set(b, h->value, s, 1, why) : value_end(b, *h, s, 0, why);
        Item item;
        item.offset = base + at;
        if (!end) {
            item.data_set = b.subspan(h->value);
            item.cut = why;
            items.push_back(item);
            break;
        }
        item.data_set = b.subspan(h->value, h->length == kUndefinedLength ? *end - 8 - h->value : h->length);
        items.push_back(item);
        at = *end;
    }
    return items;
}

std::string text(ByteView value) {
    std::string s(as_text(value));
    while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
    const std::size_t start = s.find_first_not_of(' ');
    return start == std::string::npos ? "" : s.substr(start);
}

std::optional<std::uint16_t> u16(ByteView value, Syntax s) {
    if (value.size() != 2) return std::nullopt;
    return read16(value, 0, s.big_endian);
}

std::optional<std::uint32_t> u32(ByteView value, Syntax s) {
    if (value.size() != 4) return std::nullopt;
    return read32(value, 0, s.big_endian);
}

const Element* find(const std::vector<Element>& elements, std::uint32_t t) {
    const auto it = std::find_if(elements.begin(), elements.end(), [&](const Element& e) { return e.tag == t; });
    return it == elements.end() ? nullptr : &*it;
}

}  // namespace vistf::io::dicom
