// VTK XML ImageData (.vti): inline ascii/base64 or appended raw/base64 arrays, optional
// vtkZLibDataCompressor blocks, UInt32 or UInt64 block headers, either byte order.
//
// The XML part is read with a small tag scanner rather than an XML library: appended raw
// data is binary and not well-formed XML, which is why VTK itself special-cases it.
#include <algorithm>
#include <map>
#include <string>

#include "engine/io/payload.hpp"
#include "engine/io/readers.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"

namespace vistf::io {

namespace {

struct Tag {
    std::string name;  ///< "DataArray", "/DataArray", ...
    std::map<std::string, std::string> attrs;
    std::size_t begin = 0, end = 0;  ///< byte range of "<...>" in the file
};

// Next tag starting at or after `pos` in `t`, within `limit`; nullopt at the end.
std::optional<Tag> next_tag(std::string_view t, std::size_t pos, std::size_t limit, const std::string& name) {
    while (true) {
        const auto lt = t.find('<', pos);
        if (lt == std::string_view::npos || lt >= limit) return std::nullopt;
        if (t.substr(lt, 4) == "<!--") {
            const auto close = t.find("-->", lt);
            if (close == std::string_view::npos) throw InputError(name + ": unterminated XML comment");
            pos = close + 3;
            continue;
        }
        const auto gt = t.find('>', lt);
        if (gt == std::string_view::npos || gt >= limit) throw InputError(name + ": unterminated XML tag");
        Tag tag;
        tag.begin = lt;
        tag.end = gt + 1;
        std::string_view inner = t.substr(lt + 1, gt - lt - 1);
        if (!inner.empty() && (inner.front() == '?' || inner.front() == '!')) { pos = gt + 1; continue; }
        if (!inner.empty() && inner.back() == '/') inner.remove_suffix(1);
        std::size_t i = 0;
        while (i < inner.size() && !std::isspace(static_cast<unsigned char>(inner[i]))) ++i;
        tag.name = std::string(inner.substr(0, i));
        while (i < inner.size()) {
            while (i < inner.size() && std::isspace(static_cast<unsigned char>(inner[i]))) ++i;
            const auto eq = inner.find('=', i);
            if (eq == std::string_view::npos) break;
            const std::string key(text::trim(inner.substr(i, eq - i)));
            std::size_t q = eq + 1;
            while (q < inner.size() && std::isspace(static_cast<unsigned char>(inner[q]))) ++q;
            if (q >= inner.size() || (inner[q] != '"' && inner[q] != '\'')) throw InputError(name + ": malformed attribute in <" + tag.name + ">");
            const auto close = inner.find(inner[q], q + 1);
            if (close == std::string_view::npos) throw InputError(name + ": unterminated attribute in <" + tag.name + ">");
            tag.attrs[key] = std::string(inner.substr(q + 1, close - q - 1));
            i = close + 1;
        }
        return tag;
    }
}

std::optional<ScalarType> vtk_type(const std::string& t) {
    static const std::map<std::string, ScalarType> types = {
        {"Int8", ScalarType::i8},   {"UInt8", ScalarType::u8},   {"Int16", ScalarType::i16}, {"UInt16", ScalarType::u16},
        {"Int32", ScalarType::i32}, {"UInt32", ScalarType::u32}, {"Float32", ScalarType::f32}, {"Float64", ScalarType::f64},
        {"Char", ScalarType::i8}, {"UnsignedChar", ScalarType::u8}, {"Short", ScalarType::i16}, {"UnsignedShort", ScalarType::u16},
        {"Int", ScalarType::i32}, {"UnsignedInt", ScalarType::u32}, {"Float", ScalarType::f32}, {"Double", ScalarType::f64},
    };
    const auto it = types.find(t);
    return it == types.end() ? std::nullopt : std::optional(it->second);
}

struct Layout {
    std::size_t header_size = 4;  ///< UInt32 or UInt64 block-header words
    bool big_endian = false;
    bool compressed = false;
};

std::uint64_t read_word(ByteView b, std::size_t i, const Layout& l, const std::string& name) {
    if ((i + 1) * l.header_size > b.size()) throw InputError(name + ": array header is truncated");
    const std::byte* p = b.data() + i * l.header_size;
    if (l.header_size == 8) return l.big_endian ? load_swapped<std::uint64_t>(p) : load_le<std::uint64_t>(p);
    return l.big_endian ? load_swapped<std::uint32_t>(p) : load_le<std::uint32_t>(p);
}

// Decodes a binary array whose bytes start at `b` (header words then data), at most
// `want` bytes of payload.
Bytes decode_binary(ByteView b, const Layout& l, std::size_t want, const std::string& name) {
    if (!l.compressed) {
        const std::uint64_t n = read_word(b, 0, l, name);
        const ByteView d = b.subspan(l.header_size);
        if (n < want || d.size() < want)
            throw InputError(name + ": array data is truncated: " + std::to_string(std::min<std::uint64_t>(n, d.size())) + " bytes, expected " + std::to_string(want));
        return Bytes(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(want));
    }
    const std::uint64_t blocks = read_word(b, 0, l, name), block_size = read_word(b, 1, l, name), last = read_word(b, 2, l, name);
    if (blocks == 0 || block_size == 0 || blocks > (b.size() / l.header_size)) throw InputError(name + ": invalid compressed block header");
    std::size_t offset = (3 + blocks) * l.header_size;
    Bytes out;
    out.reserve(want);
    for (std::uint64_t k = 0; k < blocks && out.size() < want; ++k) {
        const std::uint64_t csize = read_word(b, 3 + k, l, name);
        if (csize > b.size() || offset + csize > b.size()) throw InputError(name + ": compressed block " + std::to_string(k) + " is truncated");
        const std::uint64_t usize = (k + 1 == blocks && last != 0) ? last : block_size;
        const Bytes piece = inflate(b.subspan(offset, csize), std::min<std::uint64_t>(usize, want - out.size()), name);
        out.insert(out.end(), piece.begin(), piece.end());
        offset += csize;
    }
    if (out.size() < want) throw InputError(name + ": array data is truncated: " + std::to_string(out.size()) + " bytes, expected " + std::to_string(want));
    return out;
}

std::size_t base64_chars(std::size_t bytes) { return (bytes + 2) / 3 * 4; }

// Base64 text of a binary array. VTK encodes the block header and the data separately,
// each with its own padding; when the header length is a multiple of 3 both agree.
Bytes decode_base64_array(std::string_view t, const Layout& l, std::size_t want, const std::string& name) {
    std::string clean;
    clean.reserve(t.size());
    for (char c : t) if (!std::isspace(static_cast<unsigned char>(c))) clean.push_back(c);
    std::size_t header_bytes = l.header_size;
    if (l.compressed) {
        const Bytes first = base64_decode(std::string_view(clean).substr(0, base64_chars(l.header_size)), name);
        const std::uint64_t blocks = read_word(first, 0, l, name);
        if (blocks > clean.size()) throw InputError(name + ": invalid compressed block header");
        header_bytes = (3 + blocks) * l.header_size;
    }
    const std::size_t hc = base64_chars(header_bytes);
    if (hc > clean.size()) throw InputError(name + ": array data is truncated");
    const bool separate = clean[hc - 1] == '=' || header_bytes % 3 == 0;
    Bytes bytes;
    if (separate) {
        bytes = base64_decode(std::string_view(clean).substr(0, hc), name);
        bytes.resize(header_bytes);
        const Bytes data = base64_decode(std::string_view(clean).substr(hc), name);
        bytes.insert(bytes.end(), data.begin(), data.end());
    } else {
        bytes = base64_decode(clean, name);
    }
    return decode_binary(bytes, l, want, name);
}

}  // namespace

Volume read_vti(ByteView file, const std::string& name) {
    const std::string_view t = as_text(file);
    // Everything before <AppendedData ...> is XML; the appended section may be binary.
    const auto appended_at = t.find("<AppendedData");
    const std::size_t xml_end = appended_at == std::string_view::npos ? t.size() : appended_at;

    VolumeHeader vh;
    vh.format = "vti";
    Layout layout;
    bool saw_vtkfile = false, saw_image = false;
    std::string scalars_name;
    std::optional<Tag> chosen;  // the DataArray we read
    std::size_t chosen_content = 0, chosen_content_end = 0;
    bool in_point_data = false;
    std::size_t pos = 0;
    while (auto tag = next_tag(t, pos, xml_end, name)) {
        pos = tag->end;
        if (tag->name == "VTKFile") {
            saw_vtkfile = true;
            if (tag->attrs["type"] != "ImageData") throw InputError(name + ": VTK XML file of type \"" + tag->attrs["type"] + "\", expected ImageData");
            vh.big_endian = layout.big_endian = tag->attrs["byte_order"] == "BigEndian";
            if (tag->attrs.count("header_type")) {
                if (tag->attrs["header_type"] == "UInt64") layout.header_size = 8;
                else if (tag->attrs["header_type"] != "UInt32") throw InputError(name + ": unsupported header_type \"" + tag->attrs["header_type"] + "\"");
            }
            if (tag->attrs.count("compressor")) {
                if (tag->attrs["compressor"] != "vtkZLibDataCompressor")
                    throw InputError(name + ": unsupported compressor \"" + tag->attrs["compressor"] + "\" (only zlib)");
                layout.compressed = true;
            }
        } else if (tag->name == "ImageData") {
            saw_image = true;
            const auto ext = text::parse_ints(tag->attrs["WholeExtent"], 6);
            if (!ext) throw InputError(name + ": ImageData has no valid WholeExtent");
            for (int a = 0; a < 3; ++a) vh.dims[a] = (*ext)[2 * a + 1] - (*ext)[2 * a] + 1;
            if (tag->attrs.count("Spacing")) {
                const auto sp = text::parse_doubles(tag->attrs["Spacing"], 3);
                if (!sp) throw InputError(name + ": malformed Spacing");
                for (int a = 0; a < 3; ++a) vh.spacing[a] = (*sp)[a];
            }
        } else if (tag->name == "Piece") {
            if (tag->attrs.count("Extent") && text::parse_ints(tag->attrs["Extent"], 6)) {
                const auto ext = *text::parse_ints(tag->attrs["Extent"], 6);
                for (int a = 0; a < 3; ++a)
                    if (ext[2 * a + 1] - ext[2 * a] + 1 != vh.dims[a])
                        throw InputError(name + ": pieces smaller than the whole extent are not supported");
            }
        } else if (tag->name == "PointData") {
            in_point_data = true;
            scalars_name = tag->attrs["Scalars"];
        } else if (tag->name == "/PointData") {
            in_point_data = false;
        } else if (tag->name == "DataArray" && in_point_data) {
            const int comps = tag->attrs.count("NumberOfComponents") ? static_cast<int>(text::parse_int(tag->attrs["NumberOfComponents"]).value_or(0)) : 1;
            const bool wanted = scalars_name.empty() ? comps == 1 : tag->attrs["Name"] == scalars_name;
            if (wanted && !chosen) {
                if (comps != 1) throw InputError(name + ": scalars \"" + tag->attrs["Name"] + "\" have " + std::to_string(comps) + " components; only 1 is supported");
                chosen = *tag;
                chosen_content = tag->end;
                const auto close = t.find("</DataArray>", tag->end);
                chosen_content_end = close == std::string_view::npos ? tag->end : close;
            }
        }
    }
    if (!saw_vtkfile) throw InputError(name + ": not a VTK XML file (no <VTKFile> element)");
    if (!saw_image) throw InputError(name + ": no <ImageData> element");
    if (!chosen) throw InputError(name + ": no scalar point-data array");
    const auto type = vtk_type(chosen->attrs["type"]);
    if (!type) throw InputError(name + ": unsupported DataArray type \"" + chosen->attrs["type"] + "\"");
    vh.type = *type;
    const std::size_t total = checked_payload_bytes(vh, name);

    Bytes payload;
    const std::string format = chosen->attrs["format"];
    if (format == "ascii") {
        const auto tokens = text::split(t.substr(chosen_content, chosen_content_end - chosen_content));
        const std::size_t n = total / scalar_size(vh.type);
        if (tokens.size() < n) throw InputError(name + ": ascii array is truncated: " + std::to_string(tokens.size()) + " of " + std::to_string(n) + " values");
        payload.resize(total);
        for (std::size_t i = 0; i < n; ++i) {
            const auto d = text::parse_double(tokens[i]);
            if (!d) throw InputError(name + ": non-numeric value in ascii array");
            if (!store_scalar(*d, vh.type, payload.data() + i * scalar_size(vh.type)))
                throw InputError(name + ": ascii value " + std::string(tokens[i].substr(0, 32)) + " does not fit type " +
                                 std::string(scalar_name(vh.type)));
        }
        vh.big_endian = false;  // text values are already native
    } else if (format == "binary") {
        payload = decode_base64_array(t.substr(chosen_content, chosen_content_end - chosen_content), layout, total, name);
    } else if (format == "appended") {
        if (appended_at == std::string_view::npos) throw InputError(name + ": array is \"appended\" but there is no <AppendedData>");
        const auto app = next_tag(t, appended_at, t.size(), name);
        const auto underscore = t.find('_', app->end);
        if (underscore == std::string_view::npos) throw InputError(name + ": <AppendedData> has no '_' marker");
        const auto off = text::parse_int(chosen->attrs["offset"]);
        if (!off || *off < 0 || static_cast<std::size_t>(*off) > t.size() - underscore - 1)
            throw InputError(name + ": invalid appended-data offset \"" + chosen->attrs["offset"] + "\"");
        const std::size_t start = underscore + 1 + static_cast<std::size_t>(*off);
        const std::string enc = app->attrs.count("encoding") ? app->attrs.at("encoding") : "raw";
        if (enc == "raw") payload = decode_binary(file.subspan(start), layout, total, name);
        else if (enc == "base64") {
            auto end = t.find('<', start);
            payload = decode_base64_array(t.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start), layout, total, name);
        } else throw InputError(name + ": unsupported AppendedData encoding \"" + enc + "\"");
    } else {
        throw InputError(name + ": unsupported DataArray format \"" + format + "\"");
    }
    return make_volume(std::move(vh), std::move(payload), name);
}

}  // namespace vistf::io
