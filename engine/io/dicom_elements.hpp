#pragma once
// A bounded walk over DICOM data elements (PS3.5 §7): the file meta group, and the top-level
// elements of a data set in explicit or implicit VR, little or big endian, with defined or
// undefined lengths. It reads what the DICOMDIR index needs (its records, and the few header
// fields of the files it names) without GDCM, so a malformed index is an error or a warning
// in-process, never an abort. Pixel data is not decoded here: series go through GDCM.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/io/bytes.hpp"

namespace vistf::io::dicom {

constexpr std::uint32_t tag(std::uint16_t group, std::uint16_t element) { return std::uint32_t{group} << 16 | element; }
constexpr std::uint32_t kUndefinedLength = 0xffffffffu;

/// "(0004,1220)", for messages.
std::string tag_name(std::uint32_t tag);

struct Syntax {
    bool explicit_vr = true;
    bool big_endian = false;
};

/// One element: its tag, VR (empty in implicit VR) and value, as a view into the file.
/// `offset` is where its header starts, from the file's first byte. A sequence's value is the
/// bytes of its items; with undefined length the view ends before its delimiter.
struct Element {
    std::uint32_t tag = 0;
    std::string vr;
    std::size_t offset = 0;
    ByteView value;
};

/// The file meta group (PS3.10 §7.1), always explicit VR little endian.
struct Meta {
    std::string media_storage_class;  ///< (0002,0002), without padding
    std::string transfer_syntax;      ///< (0002,0010), without padding
    std::size_t data_set = 0;         ///< where the data set starts
};

/// nullopt when the bytes have no "DICM" preamble; InputError naming `name` when its meta
/// group runs past the file.
std::optional<Meta> read_meta(ByteView file, const std::string& name);

/// The data set's encoding; InputError naming `name` for a deflated or unknown one.
Syntax syntax_of(const Meta& meta, const std::string& name);

/// How deep sequences may nest (an item's data set holding a sequence is one level): real
/// files nest a few deep; the bound keeps a crafted file from exhausting the stack.
constexpr int kMaxNesting = 32;

/// Why a walk or an item ends before its bytes do.
enum class Cut : std::uint8_t {
    none,
    at_end,    ///< a value or item runs past the bytes, or what follows is no element header
    too_deep,  ///< its sequences nest more than kMaxNesting deep
};

/// The elements of the data set in `bytes` (its top level only), each read to its end.
/// `base` is the offset of bytes[0] in the file. An element whose value runs past the bytes,
/// or nests too deep, ends the walk: `cut` then says which, the elements before it are
/// returned, and the last keeps the part of its value there is.
struct Walk {
    std::vector<Element> elements;
    Cut cut = Cut::none;
};
Walk walk(ByteView bytes, std::size_t base, Syntax syntax, std::uint32_t stop_after = 0xffffffffu);

/// The items of a sequence's value: each item's data set, and where its item header starts.
struct Item {
    std::size_t offset = 0;
    ByteView data_set;
    Cut cut = Cut::none;  ///< its end was not found (the part there is): why
};
std::vector<Item> items_of(ByteView sequence_value, std::size_t base, Syntax syntax);

/// Values, from an element of `syntax`: text without DICOM's padding; binary numbers in the
/// data set's byte order (nullopt when the value has another size).
std::string text(ByteView value);
std::optional<std::uint16_t> u16(ByteView value, Syntax syntax);
std::optional<std::uint32_t> u32(ByteView value, Syntax syntax);

/// The first element with `tag` in a walk, or nullptr.
const Element* find(const std::vector<Element>& elements, std::uint32_t tag);

}  // namespace vistf::io::dicom
