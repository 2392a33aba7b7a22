// NRRD (.nrrd attached, .nhdr detached), per the NRRD0001-5 file format specification:
// raw, gzip, ascii and hex encodings, both endians, "data file" as one name, a LIST, or a
// printf-style pattern with min max step.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstring>
#include <cmath>
#include <optional>
#include <map>
#include <string>

#include "engine/io/header_lines.hpp"
#include "engine/io/payload.hpp"
#include "engine/io/readers.hpp"
#include "engine/volume/patient_axes.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"

namespace vistf::io {

namespace {

enum class Encoding { raw, gzip, ascii, hex };

struct NrrdHeader {
    VolumeHeader vh;
    Encoding encoding = Encoding::raw;
    std::vector<std::string> data_files;  ///< empty: attached data
    std::int64_t line_skip = 0;
    std::int64_t byte_skip = 0;
    // A 4-D NRRD: its sizes, and the one axis that is not spatial (its volumes, --frame).
    std::array<std::int64_t, 4> sizes4{1, 1, 1, 1};
    int frame_axis = -1;  ///< -1: 3-D or less
};

bool spatial_kind(std::string_view kind) {
    const std::string k = text::lower(kind);
    return k == "domain" || k == "space";
}

// The axis of a 4-D NRRD that holds its volumes: the one whose "kinds" entry is not spatial,
// else the one whose "space directions" entry is "none", else a leading axis of size 1 (a
// scalar "kinds" axis some writers add), else the last (x y z t, as ITK writes a time series).
int frame_axis_of(const std::map<std::string, std::string>& fields, const std::vector<std::int64_t>& s, const std::string& name) {
    auto single = [](const std::vector<bool>& flags) {
        int found = -1;
        for (int a = 0; a < static_cast<int>(flags.size()); ++a)
            if (flags[static_cast<std::size_t>(a)]) {
                if (found >= 0) return -2;
                found = a;
            }
        return found;
    };
    if (const auto it = fields.find("kinds"); it != fields.end()) {
        const auto kinds = text::split(it->second);
        if (kinds.size() != 4) throw InputError(name + ": \"kinds\" must have 4 entries");
        std::vector<bool> other;
        for (const auto k : kinds) other.push_back(!spatial_kind(k));
        const int a = single(other);
        if (a >= 0) return a;
        if (a == -2) throw InputError(name + ": 4-D NRRD with more than one non-spatial axis (\"kinds: " + it->second + "\")");
    }
    if (const auto it = fields.find("space directions"); it != fields.end()) {
        std::vector<bool> none;
        std::string_view rest = it->second;
        for (std::size_t at; (at = rest.find_first_of("n(")) != std::string_view::npos;) {
            rest.remove_prefix(at);
            none.push_back(rest.front() == 'n');
            const std::size_t end = rest.front() == 'n' ? 4 : rest.find(')');
            if (end == std::string_view::npos) break;  // malformed: parse_header says so
            rest.remove_prefix(std::min<std::size_t>(end + (rest.front() == 'n' ? 0 : 1), rest.size()));
        }
        if (none.size() == 4) {
            const int a = single(none);
            if (a >= 0) return a;
        }
    }
    return s[0] == 1 ? 0 : 3;
}

// "(a,b,c)" -> its components
std::vector<double> vector_components(std::string_view v, const std::string& name) {
    v = text::trim(v);
    if (v.size() < 2 || v.front() != '(' || v.back() != ')') throw InputError(name + ": malformed space direction " + std::string(v));
    std::vector<double> out;
    for (auto c : text::split(v.substr(1, v.size() - 2), ", ")) {
        const auto d = text::parse_double(c);
        if (!d) throw InputError(name + ": malformed space direction " + std::string(v));
        out.push_back(*d);
    }
    return out;
}

double norm_of_vector(std::string_view v, const std::string& name) {
    double s2 = 0;
    for (const double d : vector_components(v, name)) s2 += d * d;
    return std::sqrt(s2);
}

// The signs that turn a 3-D patient space's coordinates into RAS+; nullopt for spaces
// without anatomical meaning ("3D-right-handed", "scanner-xyz").
std::optional<std::array<double, 3>> ras_signs(std::string space) {
    space = text::lower(space);
    if (space == "right-anterior-superior" || space == "ras") return std::array<double, 3>{1, 1, 1};
    if (space == "left-anterior-superior" || space == "las") return std::array<double, 3>{-1, 1, 1};
    if (space == "left-posterior-superior" || space == "lps") return std::array<double, 3>{-1, -1, 1};
    return std::nullopt;
}

Bytes decode_ascii(std::string_view t, const VolumeHeader& vh, std::size_t count, const std::string& name) {
    Bytes out(count * scalar_size(vh.type));
    std::size_t i = 0;
    for (auto tok : text::split(t, " \t\r\n,")) {
        if (i == count) break;
        const auto d = text::parse_double(tok);
        if (!d) throw InputError(name + ": non-numeric value \"" + std::string(tok.substr(0, 32)) + "\" in ascii data");
        if (!store_scalar(*d, vh.type, out.data() + i * scalar_size(vh.type)))
            throw InputError(name + ": ascii value " + std::string(tok.substr(0, 32)) + " does not fit type " + std::string(scalar_name(vh.type)));
        ++i;
    }
    if (i < count) throw InputError(name + ": ascii data is truncated: " + std::to_string(i) + " of " + std::to_string(count) + " values");
    return out;
}

Bytes decode_hex(std::string_view t, std::size_t nbytes, const std::string& name) {
    Bytes out;
    out.reserve(nbytes);
    int hi = -1;
    for (char c : t) {
        if (out.size() == nbytes) break;
        int v;
        if (c >= '0' && c <= '9') v = c - '0';
        else if (c >= 'a' && c <= 'f') v = c - 'a' + 10;
        else if (c >= 'A' && c <= 'F') v = c - 'A' + 10;
        else if (c == ' ' || c == '\n' || c == '\r' || c == '\t') continue;
        else throw InputError(name + ": invalid character in hex data");
        if (hi < 0) hi = v;
        else { out.push_back(static_cast<std::byte>(hi * 16 + v)); hi = -1; }
    }
    if (out.size() < nbytes) throw InputError(name + ": hex data is truncated");
    return out;
}

ByteView skip_lines(ByteView b, std::int64_t lines, const std::string& name) {
    std::size_t pos = 0;
    for (std::int64_t l = 0; l < lines; ++l) {
        const auto nl = std::find(b.begin() + static_cast<std::ptrdiff_t>(pos), b.end(), std::byte{'\n'});
        if (nl == b.end()) throw InputError(name + ": \"line skip\" goes past the end of the data");
        pos = static_cast<std::size_t>(nl - b.begin()) + 1;
    }
    return b.subspan(pos);
}

// Decodes one data file's (or the attached section's) bytes, producing at most `want` bytes.
Bytes decode_piece(ByteView b, const NrrdHeader& h, std::size_t want, const std::string& name, const Progress& progress) {
    b = skip_lines(b, h.line_skip, name);
    const std::size_t elem = scalar_size(h.vh.type);
    auto apply_byte_skip = [&](ByteView data) -> ByteView {
        if (h.byte_skip == -1) {
            if (data.size() < want) throw InputError(name + ": voxel data is truncated: " + std::to_string(data.size()) + " bytes, expected " + std::to_string(want));
            return data.subspan(data.size() - want);
        }
        if (static_cast<std::size_t>(h.byte_skip) > data.size()) throw InputError(name + ": \"byte skip\" goes past the end of the data");
        return data.subspan(static_cast<std::size_t>(h.byte_skip));
    };
    switch (h.encoding) {
        case Encoding::raw: {
            const ByteView d = apply_byte_skip(b);
            return Bytes(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(std::min(want, d.size())));
        }
        case Encoding::gzip: {
            if (h.byte_skip == -1) throw InputError(name + ": \"byte skip: -1\" is only allowed with raw encoding");
            const Bytes all = inflate(b, want + static_cast<std::size_t>(h.byte_skip), name, /*allow_short=*/true, progress);
            const ByteView d = apply_byte_skip(all);
            return Bytes(d.begin(), d.end());
        }
        case Encoding::ascii:
            return decode_ascii(as_text(b), h.vh, want / elem, name);
        case Encoding::hex:
            return decode_hex(as_text(b), want, name);
    }
    return {};
}

NrrdHeader parse_header(const HeaderLines& lines, const std::string& name) {
    NrrdHeader h;
    h.vh.format = "nrrd";
    std::map<std::string, std::string> fields;
    std::size_t i = 1;  // line 0 is the magic
    for (; i < lines.lines.size(); ++i) {
        const std::string& line = lines.lines[i];
        if (line.empty() || line[0] == '#') continue;
        if (line.find(":=") != std::string::npos) continue;  // key/value pair: not a field
        const auto colon = line.find(": ");
        if (colon == std::string::npos)
            throw InputError(name + ": line " + std::to_string(i + 1) + ": malformed header line \"" + line.substr(0, 60) + "\"");
        const std::string_view line_view(line);
        const std::string field = text::lower(text::trim(line_view.substr(0, colon)));
        const std::string value(text::trim(line_view.substr(colon + 2)));
        if (field == "data file" || field == "datafile") {
            // The LIST form consumes every remaining line as a file name.
            const auto parts = text::split(value);
            if (!parts.empty() && parts[0] == "LIST") {
                for (++i; i < lines.lines.size(); ++i)
                    if (!text::trim(lines.lines[i]).empty()) h.data_files.emplace_back(text::trim(lines.lines[i]));
                break;
            }
            if (parts.size() >= 4) {
                h.data_files = expand_file_range(std::string(parts[0]), parts[1], parts[2], parts[3], "\"data file\" pattern \"" + value + "\"", name);
            } else {
                h.data_files.push_back(value);
            }
            continue;
        }
        fields[field] = value;
    }
    auto need = [&](const char* f) -> const std::string& {
        const auto it = fields.find(f);
        if (it == fields.end()) throw InputError(name + ": NRRD header has no \"" + std::string(f) + "\" field");
        return it->second;
    };
    const auto dim = text::parse_int(need("dimension"));
    if (!dim || *dim < 1 || *dim > 4) throw InputError(name + ": unsupported dimension " + need("dimension") + " (1 to 3 spatial axes)");
    const auto sizes = text::parse_ints(need("sizes"), static_cast<std::size_t>(*dim));
    if (!sizes) throw InputError(name + ": \"sizes\" must list " + std::to_string(*dim) + " integers");
    std::vector<std::int64_t> s = *sizes;
    std::vector<int> spatial;  // the file's axes that are x, y, z
    if (*dim == 4) {
        h.frame_axis = frame_axis_of(fields, s, name);
        for (int a = 0; a < 4; ++a) {
            if (s[static_cast<std::size_t>(a)] < 1) throw InputError(name + ": invalid size " + std::to_string(s[static_cast<std::size_t>(a)]) + " of axis " + std::to_string(a));
            h.sizes4[static_cast<std::size_t>(a)] = s[static_cast<std::size_t>(a)];
            if (a != h.frame_axis) spatial.push_back(a);
        }
    } else {
        for (int a = 0; a < *dim; ++a) spatial.push_back(a);
    }
    for (int a = 0; a < 3; ++a) h.vh.dims[a] = a < static_cast<int>(spatial.size()) ? s[static_cast<std::size_t>(spatial[static_cast<std::size_t>(a)])] : 1;

    const auto type = parse_scalar_type(need("type"));
    if (!type) throw InputError(name + ": unsupported NRRD type \"" + need("type") + "\"");
    h.vh.type = *type;

    const std::string enc = text::lower(need("encoding"));
    if (enc == "raw") h.encoding = Encoding::raw;
    else if (enc == "gzip" || enc == "gz") h.encoding = Encoding::gzip;
    else if (enc == "ascii" || enc == "text" || enc == "txt") h.encoding = Encoding::ascii;
    else if (enc == "hex") h.encoding = Encoding::hex;
    else throw InputError(name + ": unsupported NRRD encoding \"" + enc + "\"");

    if (scalar_size(h.vh.type) > 1 && (h.encoding == Encoding::raw || h.encoding == Encoding::gzip || h.encoding == Encoding::hex)) {
        const std::string endian = text::lower(need("endian"));
        if (endian != "little" && endian != "big") throw InputError(name + ": invalid endian \"" + endian + "\"");
        h.vh.big_endian = endian == "big";
    }

    if (const auto it = fields.find("space directions"); it != fields.end()) {
        std::vector<std::string_view> vecs;
        std::string_view rest = it->second;
        while (!(rest = text::trim(rest)).empty()) {
            if (rest.substr(0, 4) == "none") { vecs.push_back("none"); rest.remove_prefix(4); continue; }
            const auto close = rest.find(')');
            if (rest.front() != '(' || close == std::string_view::npos) throw InputError(name + ": malformed \"space directions\"");
            vecs.push_back(rest.substr(0, close + 1));
            rest.remove_prefix(close + 1);
        }
        if (static_cast<std::int64_t>(vecs.size()) != *dim) throw InputError(name + ": \"space directions\" must have " + std::to_string(*dim) + " entries");
        for (int a = 0; a < static_cast<int>(spatial.size()); ++a)
            if (const auto v = vecs[static_cast<std::size_t>(spatial[static_cast<std::size_t>(a)])]; v != "none") h.vh.spacing[a] = norm_of_vector(v, name);
        const auto space = fields.find("space");
        const auto signs = space != fields.end() ? ras_signs(std::string(text::trim(space->second))) : std::nullopt;
        if (signs && spatial.size() == 3) {
            PatientAxes cols{};
            bool complete = true;
            for (std::size_t a = 0; a < 3; ++a) {
                const auto v = vecs[static_cast<std::size_t>(spatial[a])];
                const auto c = v == "none" ? std::vector<double>{} : vector_components(v, name);
                if (c.size() != 3) complete = false;
                else
                    for (std::size_t k = 0; k < 3; ++k) cols[a][k] = c[k] * (*signs)[k];
            }
            if (complete) h.vh.patient_axes = normalized_axes(cols);
            // "space origin": the centre of the first sample, in the same space. One that is
            // malformed is left out (the volume was read without it before), with a warning.
            if (const auto o = fields.find("space origin"); h.vh.patient_axes && o != fields.end()) {
                std::vector<double> c;
                try {
                    c = vector_components(o->second, name);
                } catch (const InputError&) {
                }
                if (c.size() == 3 && std::all_of(c.begin(), c.end(), [](double x) { return std::isfinite(x); }))
                    h.vh.origin = std::array<double, 3>{c[0] * (*signs)[0], c[1] * (*signs)[1], c[2] * (*signs)[2]};
                else
                    h.vh.warnings.push_back(name + ": \"space origin: " + o->second + "\" is not three finite numbers; the volume's position is left out");
            }
        }
    } else if (const auto sp = fields.find("spacings"); sp != fields.end()) {
        const auto parts = text::split(sp->second);
        if (static_cast<std::int64_t>(parts.size()) != *dim) throw InputError(name + ": \"spacings\" must list " + std::to_string(*dim) + " values");
        for (int a = 0; a < static_cast<int>(spatial.size()); ++a) {
            const auto part = parts[static_cast<std::size_t>(spatial[static_cast<std::size_t>(a)])];
            const auto v = text::lower(part) == "nan" ? std::optional<double>(1.0) : text::parse_double(part);
            if (!v) throw InputError(name + ": malformed \"spacings\" value \"" + std::string(part) + "\"");
            h.vh.spacing[a] = *v;
        }
    }
    if (const auto it = fields.find("line skip"); it != fields.end()) {
        const auto v = text::parse_int(it->second);
        if (!v || *v < 0) throw InputError(name + ": invalid \"line skip\"");
        h.line_skip = *v;
    }
    if (const auto it = fields.find("byte skip"); it != fields.end()) {
        const auto v = text::parse_int(it->second);
        if (!v || *v < -1) throw InputError(name + ": invalid \"byte skip\"");
        h.byte_skip = *v;
    }
    return h;
}

}  // namespace

std::vector<std::string> expand_file_range(const std::string& pattern, std::string_view lo_text, std::string_view hi_text,
                                           std::string_view step_text, const std::string& spec, const std::string& name) {
    const auto lo = text::parse_int(lo_text), hi = text::parse_int(hi_text), step = text::parse_int(step_text);
    if (!lo || !hi || !step || *step == 0 || (*hi - *lo) / *step < 0 || (*hi - *lo) / *step > 1000000)
        throw InputError(name + ": malformed " + spec);
    std::vector<std::string> files;
    for (std::int64_t k = *lo; *step > 0 ? k <= *hi : k >= *hi; k += *step) files.push_back(expand_file_pattern(pattern, k, name));
    return files;
}

std::string expand_file_pattern(const std::string& pattern, long long i, const std::string& name) {
    // Accept exactly one %d-style conversion (with optional flags/width), nothing else.
    const auto pct = pattern.find('%');
    if (pct == std::string::npos) throw InputError(name + ": file pattern \"" + pattern + "\" has no %d");
    std::size_t j = pct + 1;
    while (j < pattern.size() && (std::isdigit(static_cast<unsigned char>(pattern[j])) || pattern[j] == '0' || pattern[j] == '-')) ++j;
    if (j >= pattern.size() || (pattern[j] != 'd' && pattern[j] != 'i' && pattern[j] != 'u') || pattern.find('%', j) != std::string::npos ||
        j - pct > 4)
        throw InputError(name + ": unsupported file pattern \"" + pattern + "\" (one %d conversion expected)");
    const std::string spec = pattern.substr(pct, j - pct) + "lld";
    char buf[64];
    std::snprintf(buf, sizeof buf, spec.c_str(), i);
    return pattern.substr(0, pct) + buf + pattern.substr(j + 1);
}

Volume read_nrrd(ByteView file, const std::string& name, const DataFileLoader& load, const Progress& progress, std::int64_t frame) {
    const std::string_view head = as_text(file.subspan(0, std::min<std::size_t>(file.size(), 8)));
    if (head.size() < 8 || head.substr(0, 7) != "NRRD000" || head[7] < '1' || head[7] > '9')
        throw InputError(name + ": not a NRRD file (missing \"NRRD000x\" magic)");
    const HeaderLines lines = read_header_lines(file, /*stop_at_blank=*/true, [](std::string_view) { return false; });
    NrrdHeader h = parse_header(lines, name);
    const std::int64_t frames = h.frame_axis >= 0 ? h.sizes4[static_cast<std::size_t>(h.frame_axis)] : 1;
    check_frame(frame, frames, name, h.vh.warnings);
    const std::size_t total = checked_frames_bytes(h.vh, frames, name);

    Bytes payload;
    if (h.data_files.empty()) {
        if (!lines.ended_by_blank) throw InputError(name + ": header has no blank line and no \"data file\": no voxel data");
        payload = decode_piece(file.subspan(lines.data_offset), h, total, name, progress);
    } else {
        payload.reserve(total);
        // Each file holds an equal share when the total divides evenly (one slice per file).
        const std::size_t n = h.data_files.size();
        const std::size_t share = total % n == 0 ? total / n : total;
        for (const std::string& f : h.data_files) {
            if (payload.size() >= total) break;
            const Bytes piece_file = load(f);
            const Bytes piece = decode_piece(piece_file, h, std::min(share, total - payload.size()), f, progress);
            payload.insert(payload.end(), piece.begin(), piece.end());
        }
    }
    if (h.frame_axis >= 0) payload = take_frame(payload, h.sizes4, h.frame_axis, frame, scalar_size(h.vh.type), name);
    Volume v = make_volume(std::move(h.vh), std::move(payload), name);
    v.frame = frame;
    v.frames = frames;
    return v;
}

}  // namespace vistf::io
