// MetaImage (.mha with the voxels inline, .mhd with ElementDataFile), per ITK's MetaIO:
// raw or zlib-compressed (CompressedData = True), either byte order, one channel. Its
// TransformMatrix (or Rotation, Orientation) lists each grid axis's direction in turn and
// Offset (or Origin, Position) the centre of the first voxel, both in ITK's LPS patient
// space, as ITK's MetaImageIO reads them; vistf turns them into RAS+.
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <map>
#include <string>

#include "engine/io/header_lines.hpp"
#include "engine/io/payload.hpp"
#include "engine/io/readers.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"
#include "engine/volume/patient_axes.hpp"

namespace vistf::io {

namespace {

std::optional<ScalarType> met_type(const std::string& t) {
    static const std::map<std::string, ScalarType> types = {
        {"MET_UCHAR", ScalarType::u8},  {"MET_CHAR", ScalarType::i8},   {"MET_USHORT", ScalarType::u16},
        {"MET_SHORT", ScalarType::i16}, {"MET_UINT", ScalarType::u32},  {"MET_INT", ScalarType::i32},
        {"MET_ULONG", ScalarType::u32}, {"MET_LONG", ScalarType::i32},  {"MET_FLOAT", ScalarType::f32},
        {"MET_DOUBLE", ScalarType::f64},
    };
    const auto it = types.find(t);
    return it == types.end() ? std::nullopt : std::optional(it->second);
}

bool is_true(const std::string& v) { return text::lower(v) == "true" || v == "1"; }

// The first of `keys` (MetaIO's synonyms) that the header has.
template <class Get>
std::optional<std::string> first_of(const Get& get, std::initializer_list<const char*> keys) {
    for (const char* k : keys)
        if (auto v = get(k)) return v;
    return std::nullopt;
}

}  // namespace

Volume read_metaimage(ByteView file, const std::string& name, const DataFileLoader& load, const Progress& progress, std::int64_t frame) {
    // The header ends with the ElementDataFile line.
    const HeaderLines lines = read_header_lines(file, /*stop_at_blank=*/false, [](std::string_view l) {
        return text::starts_with_nocase(text::trim(l), "ElementDataFile");
    });
    std::map<std::string, std::string> kv;  // keys lower-cased
    for (std::size_t i = 0; i < lines.lines.size(); ++i) {
        const std::string& line = lines.lines[i];
        if (text::trim(line).empty()) continue;
        const auto eq = line.find('=');
        if (eq == std::string::npos)
            throw InputError(name + ": line " + std::to_string(i + 1) + ": not a MetaImage \"Key = Value\" line");
        const std::string_view line_view(line);
        kv[text::lower(text::trim(line_view.substr(0, eq)))] = std::string(text::trim(line_view.substr(eq + 1)));
    }
    auto need = [&](const char* key) -> const std::string& {
        const auto it = kv.find(text::lower(key));
        if (it == kv.end()) throw InputError(name + ": MetaImage header has no " + std::string(key));
        return it->second;
    };
    auto get = [&](const char* key) -> std::optional<std::string> {
        const auto it = kv.find(text::lower(key));
        return it == kv.end() ? std::nullopt : std::optional(it->second);
    };
    if (kv.empty() || lines.lines.empty() || !text::starts_with_nocase(text::trim(lines.lines.back()), "ElementDataFile"))
        throw InputError(name + ": not a MetaImage file (no ElementDataFile line)");
    if (const auto ot = get("ObjectType"); ot && text::lower(*ot) != "image")
        throw InputError(name + ": MetaImage ObjectType is \"" + *ot + "\", not Image");

    VolumeHeader vh;
    vh.format = "metaimage";
    const auto ndims = text::parse_int(need("NDims"));
    if (!ndims || *ndims < 1 || *ndims > 4) throw InputError(name + ": unsupported NDims = " + need("NDims") + " (1 to 4)");
    const auto dims = text::parse_ints(need("DimSize"), static_cast<std::size_t>(*ndims));
    if (!dims) throw InputError(name + ": DimSize must list " + std::to_string(*ndims) + " integers");
    for (int a = 0; a < 3; ++a) vh.dims[a] = a < *ndims ? (*dims)[a] : 1;
    // NDims = 4: the fourth axis holds the volumes (a time series), --frame picks one.
    const std::int64_t frames = *ndims == 4 ? (*dims)[3] : 1;
    if (frames < 1) throw InputError(name + ": invalid DimSize " + need("DimSize"));
    const auto spacing_text = get("ElementSpacing") ? get("ElementSpacing") : get("ElementSize");
    if (spacing_text) {
        const auto sp = text::parse_doubles(*spacing_text, static_cast<std::size_t>(*ndims));
        if (!sp) throw InputError(name + ": ElementSpacing must list " + std::to_string(*ndims) + " numbers");
        for (int a = 0; a < std::min<int>(3, static_cast<int>(*ndims)); ++a) vh.spacing[a] = (*sp)[a];
    }
    if (*ndims >= 3) {
        // Orientation: of a 4-D file, the spatial 3 x 3 block of its 4 x 4 matrix.
        const auto n = static_cast<std::size_t>(*ndims);
        if (const auto tm = first_of(get, {"TransformMatrix", "Rotation", "Orientation"})) {
            // Malformed values were ignored before they were read: they still leave the volume
            // readable, unoriented or unplaced, with a warning.
            const auto m = text::parse_doubles(*tm, n * n);
            PatientAxes cols{};
            if (m)
                for (std::size_t a = 0; a < 3; ++a)
                    for (std::size_t r = 0; r < 3; ++r) cols[a][r] = (*m)[a * n + r];
            vh.patient_axes = m ? normalized_axes(lps_to_ras(cols)) : std::nullopt;
            if (!vh.patient_axes)
                vh.warnings.push_back(name + ": the TransformMatrix \"" + *tm + "\" gives no orientation (not " + std::to_string(n * n) +
                                      " numbers, or directions zero, not finite or not independent): the volume is shown unoriented");
        }
        if (const auto off = first_of(get, {"Offset", "Origin", "Position"}); off && vh.patient_axes) {
            const auto o = text::parse_doubles(*off, n);
            if (o && std::isfinite((*o)[0]) && std::isfinite((*o)[1]) && std::isfinite((*o)[2])) vh.origin = std::array<double, 3>{-(*o)[0], -(*o)[1], (*o)[2]};
            else vh.warnings.push_back(name + ": the Offset \"" + *off + "\" is not " + std::to_string(n) + " finite numbers: the volume's position is left out");
        }
    }
    check_frame(frame, frames, name, vh.warnings);
    const auto type = met_type(need("ElementType"));
    if (!type) throw InputError(name + ": unsupported ElementType \"" + need("ElementType") + "\"");
    vh.type = *type;
    if (const auto ch = get("ElementNumberOfChannels"); ch && text::parse_int(*ch) != 1)
        throw InputError(name + ": " + *ch + " channels per voxel; only scalar volumes are supported");
    const auto msb = get("BinaryDataByteOrderMSB") ? get("BinaryDataByteOrderMSB") : get("ElementByteOrderMSB");
    vh.big_endian = msb && is_true(*msb);
    if (const auto bin = get("BinaryData"); bin && !is_true(*bin))
        throw InputError(name + ": ASCII MetaImage data is not supported");
    const bool compressed = get("CompressedData") && is_true(*get("CompressedData"));
    std::int64_t header_size = 0;
    if (const auto hs = get("HeaderSize")) {
        const auto v = text::parse_int(*hs);
        if (!v || *v < -1) throw InputError(name + ": invalid HeaderSize \"" + *hs + "\"");
        header_size = *v;
    }
    const std::size_t one = checked_payload_bytes(vh, name);
    // The volumes follow each other: read up to the end of the one asked for (all of them
    // with HeaderSize = -1, which counts back from the end of the file).
    const std::size_t total = checked_frames_bytes(vh, header_size == -1 ? frames : frame + 1, name);
    const std::size_t end = one * static_cast<std::size_t>(frame + 1);

    // Data: LOCAL (after the header), one file, LIST of files, or "pattern min max step".
    const std::string data_file = need("ElementDataFile");
    std::vector<Bytes> sources;
    const auto parts = text::split(data_file);
    if (text::lower(data_file) == "local") {
        sources.emplace_back(file.begin() + static_cast<std::ptrdiff_t>(lines.data_offset), file.end());
    } else if (!parts.empty() && text::lower(parts[0]) == "list") {
        const HeaderLines rest = read_header_lines(file.subspan(lines.data_offset), false, [](std::string_view) { return false; });
        for (const auto& l : rest.lines)
            if (!text::trim(l).empty()) sources.push_back(load(std::string(text::trim(l))));
    } else if (parts.size() >= 4 && data_file.find('%') != std::string::npos) {
        for (const auto& f : expand_file_range(std::string(parts[0]), parts[1], parts[2], parts[3], "ElementDataFile pattern \"" + data_file + "\"", name))
            sources.push_back(load(f));
    } else {
        sources.push_back(load(data_file));
    }

    Bytes payload;
    payload.reserve(total);
    for (Bytes& src : sources) {
        if (payload.size() >= total) break;
        ByteView b(src);
        const std::size_t want = total - payload.size();
        if (compressed) {
            Bytes piece = inflate(b, want, name, /*allow_short=*/sources.size() > 1, progress);
            payload.insert(payload.end(), piece.begin(), piece.end());
            continue;
        }
        if (header_size == -1) b = b.size() >= want ? b.subspan(b.size() - std::min(want, b.size())) : b;
        else if (static_cast<std::size_t>(header_size) <= b.size()) b = b.subspan(static_cast<std::size_t>(header_size));
        else throw InputError(name + ": HeaderSize " + std::to_string(header_size) + " is larger than the data file");
        payload.insert(payload.end(), b.begin(), b.begin() + static_cast<std::ptrdiff_t>(std::min(want, b.size())));
    }
    if (frame > 0) {
        if (payload.size() < end)
            throw InputError(name + ": voxel data is truncated: " + std::to_string(payload.size()) + " bytes, expected " + std::to_string(end) +
                             " up to the end of frame " + std::to_string(frame));
        payload = Bytes(payload.begin() + static_cast<std::ptrdiff_t>(end - one), payload.begin() + static_cast<std::ptrdiff_t>(end));
    }
    Volume v = make_volume(std::move(vh), std::move(payload), name);
    v.frame = frame;
    v.frames = frames;
    return v;
}

}  // namespace vistf::io
