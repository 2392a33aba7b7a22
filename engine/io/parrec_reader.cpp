// Philips PAR/REC, versions 4, 4.1 and 4.2, read as nibabel's parrec.py reads it (its
// defaults: scaling='dv', permit_truncated=False, strict_sort=False). The PAR header is text:
// "." lines of general information, then one line per 2-D image with a fixed list of columns
// per version. The REC beside it holds those images in the order of the lines, each
// x-fastest, 8- or 16-bit unsigned little-endian. Volumes are the repeats of the slice
// numbers in line order (nibabel's vol_numbers): a file of several dynamics, echoes or image
// types (magnitude, phase, ...) holds several volumes, read one at a time with `frame`.
// Values are the console's, DV = PV * rescale slope + rescale intercept, per image.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "engine/io/payload.hpp"
#include "engine/io/readers.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"
#include "engine/volume/patient_axes.hpp"

namespace vistf::io {

namespace {

// Image-line columns (0-based, in tokens) that vistf uses; the same in all three versions.
enum Column : std::size_t {
    kSlice = 0, kEcho = 1, kDynamic = 2, kPixelBits = 7, kReconX = 9, kReconY = 10, kRescaleIntercept = 11, kRescaleSlope = 12,
    kThickness = 22, kGap = 23, kOrientation = 25, kSpacingX = 28, kSpacingY = 29,
    kBValueNumber = 41, kGradientNumber = 42,  // from V4.1
};

struct ImageLine {
    std::int64_t slice = 0, echo = 0, dynamic = 0, bits = 0, recon_x = 0, recon_y = 0, orientation = 0;
    std::int64_t b_value = 0, gradient = 0;
    double intercept = 0, slope = 1, thickness = 0, gap = 0, spacing_x = 0, spacing_y = 0;
};

struct ParHeader {
    std::string version;
    std::map<std::string, std::string> general;  ///< key (before the colon) -> value
    std::vector<ImageLine> images;
};

std::size_t columns_of(const std::string& version) { return version == "V4" ? 41 : version == "V4.1" ? 48 : 49; }

ParHeader parse_par(std::string_view text, const std::string& name) {
    ParHeader h;
    enum class State { top, general, comments, images } state = State::top;
    std::size_t line_no = 0;
    std::vector<std::string_view> image_lines;
    std::vector<std::size_t> image_line_nos;
    for (std::size_t pos = 0; pos <= text.size();) {
        const std::size_t end = std::min(text.find('\n', pos), text.size());
        const std::string_view line = text::trim(text.substr(pos, end - pos));
        pos = end + 1;
        ++line_no;
        if (line.empty()) continue;
        if (state == State::top) {
            if (line.front() != '#') state = State::general;
            else if (line.find("image export tool") != std::string_view::npos) {
                const auto tokens = text::split(line);
                h.version = std::string(tokens.back());
            }
        }
        if (state == State::general) {
            if (line.front() != '.') {
                state = State::comments;
            } else {
                const std::size_t colon = line.find(':');
                if (colon == std::string_view::npos)
                    throw InputError(name + ": line " + std::to_string(line_no) + ": a general-information line without ':'");
                h.general[std::string(text::trim(line.substr(1, colon - 1)))] = std::string(text::trim(line.substr(colon + 1)));
            }
        }
        if (state == State::comments && line.front() != '#') state = State::images;
        if (state == State::images) {
            if (line.front() == '#') break;
            image_lines.push_back(line);
            image_line_nos.push_back(line_no);
        }
    }
    if (h.version.empty()) throw InputError(name + ": not a PAR header (no \"image export tool\" version line)");
    if (h.version != "V4" && h.version != "V4.1" && h.version != "V4.2")
        throw InputError(name + ": PAR version " + h.version + " is not supported (V4, V4.1 and V4.2 are)");
    if (image_lines.empty()) throw InputError(name + ": no image lines in the PAR header");
    if (image_lines.size() > (1u << 20)) throw InputError(name + ": absurdly many image lines (" + std::to_string(image_lines.size()) + ")");
    const std::size_t columns = columns_of(h.version);
    for (std::size_t i = 0; i < image_lines.size(); ++i) {
        const auto tokens = text::split(image_lines[i]);
        const std::string where = name + ": line " + std::to_string(image_line_nos[i]);
        if (tokens.size() < columns)
            throw InputError(where + ": " + std::to_string(tokens.size()) + " image columns, " + h.version + " has " + std::to_string(columns));
        auto integer = [&](std::size_t c) {
            const auto v = text::parse_int(tokens[c]);
            if (!v) throw InputError(where + ": column " + std::to_string(c + 1) + " is not an integer: \"" + std::string(tokens[c]) + "\"");
            return *v;
        };
        auto real = [&](std::size_t c) {
            const auto v = text::parse_double(tokens[c]);
            if (!v || !std::isfinite(*v)) throw InputError(where + ": column " + std::to_string(c + 1) + " is not a finite number: \"" + std::string(tokens[c]) + "\"");
            return *v;
        };
        ImageLine im;
        im.slice = integer(kSlice);
        im.echo = integer(kEcho);
        im.dynamic = integer(kDynamic);
        im.bits = integer(kPixelBits);
        im.recon_x = integer(kReconX);
        im.recon_y = integer(kReconY);
        im.intercept = real(kRescaleIntercept);
        im.slope = real(kRescaleSlope);
        im.thickness = real(kThickness);
        im.gap = real(kGap);
        im.orientation = integer(kOrientation);
        im.spacing_x = real(kSpacingX);
        im.spacing_y = real(kSpacingY);
        if (h.version != "V4") {
            im.b_value = integer(kBValueNumber);
            im.gradient = integer(kGradientNumber);
        }
        h.images.push_back(im);
    }
    return h;
}

std::int64_t general_int(const ParHeader& h, const std::string& key, const std::string& name) {
    const auto it = h.general.find(key);
    if (it == h.general.end()) throw InputError(name + ": the PAR header has no \"" + key + "\"");
    const auto v = text::parse_int(it->second);
    if (!v) throw InputError(name + ": \"" + key + "\" is not an integer: \"" + it->second + "\"");
    return *v;
}

// nibabel's _get_unique_image_prop: a property every image line must share.
template <class F>
auto unique_property(const ParHeader& h, const char* what, F&& get, const std::string& name) {
    const auto first = get(h.images.front());
    for (const ImageLine& im : h.images)
        if (get(im) != first) throw InputError(name + ": the " + std::string(what) + " varies between images, which is not supported");
    return first;
}

// nibabel's _truncation_checks: the header's maxima against what the lines hold.
void check_counts(const ParHeader& h, const std::string& name) {
    auto check = [&](const char* what, const char* key, std::int64_t ImageLine::*field) {
        if (!h.general.contains(key)) return;
        std::set<std::int64_t> values;
        for (const ImageLine& im : h.images) values.insert(im.*field);
        const std::int64_t expected = general_int(h, key, name);
        if (static_cast<std::int64_t>(values.size()) != expected)
            throw InputError(name + ": truncated or inconsistent PAR header: " + std::to_string(values.size()) + " " + what + " values, but \"" + key +
                             "\" is " + std::to_string(expected));
    };
    check("slice", "Max. number of slices/locations", &ImageLine::slice);
    check("echo", "Max. number of echoes", &ImageLine::echo);
    check("dynamic scan", "Max. number of dynamics", &ImageLine::dynamic);
    if (h.version != "V4") {
        check("diffusion b value", "Max. number of diffusion values", &ImageLine::b_value);
        check("gradient orientation", "Max. number of gradient orients", &ImageLine::gradient);
    }
}

using Mat3 = std::array<std::array<double, 3>, 3>;  // [row][column]

Mat3 mul(const Mat3& a, const Mat3& b) {
    Mat3 c{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k) c[i][j] += a[i][k] * b[k][j];
    return c;
}

// nibabel's PARRECHeader.get_affine without its translation: the angulation's rotation
// (Rz(rl) Rx(ap) Ry(fh)), the slice orientation's permutation to Philips' PSL axes, then
// PSL to RAS. Returns each grid axis's RAS+ direction.
std::optional<PatientAxes> par_axes(std::int64_t orientation, const std::array<double, 3>& angulation_deg) {
    static const Mat3 psl_to_ras{{{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}}};
    static const Mat3 to_psl[3] = {
        {{{0, 1, 0}, {0, 0, 1}, {1, 0, 0}}},    // transverse
        {{{1, 0, 0}, {0, -1, 0}, {0, 0, -1}}},  // sagittal
        {{{0, 0, 1}, {0, -1, 0}, {1, 0, 0}}},   // coronal
    };
    const double d2r = 3.14159265358979323846 / 180.0;
    const double ap = angulation_deg[0] * d2r, fh = angulation_deg[1] * d2r, rl = angulation_deg[2] * d2r;
    const Mat3 rx{{{1, 0, 0}, {0, std::cos(ap), -std::sin(ap)}, {0, std::sin(ap), std::cos(ap)}}};
    const Mat3 ry{{{std::cos(fh), 0, std::sin(fh)}, {0, 1, 0}, {-std::sin(fh), 0, std::cos(fh)}}};
    const Mat3 rz{{{std::cos(rl), -std::sin(rl), 0}, {std::sin(rl), std::cos(rl), 0}, {0, 0, 1}}};
    const Mat3 m = mul(psl_to_ras, mul(mul(mul(rz, rx), ry), to_psl[orientation - 1]));
    PatientAxes columns{};
    for (std::size_t j = 0; j < 3; ++j)
        for (std::size_t r = 0; r < 3; ++r) columns[j][r] = m[r][j];
    return normalized_axes(columns);
}

// nibabel's get_affine translation (origin 'scanner'): the grid centred on the field of view's
// middle, (dims - 1) / 2, then moved by the off-centre, which is given in Philips' (ap, fh,
// rl), that is PSL, turned into RAS+ as (-rl, -ap, fh). Needs the axes `vh` holds; nullopt
// without them or without an off-centre line, and, with a warning, when that is malformed
// (which does not keep the volume from being read).
std::optional<std::array<double, 3>> par_origin(const ParHeader& h, VolumeHeader& vh, const std::string& name) {
    const auto off = h.general.find("Off Centre midslice(ap,fh,rl) [mm]");
    if (!vh.patient_axes || off == h.general.end()) return std::nullopt;
    const auto c = text::parse_doubles(off->second, 3);
    if (!c || !std::all_of(c->begin(), c->end(), [](double a) { return std::isfinite(a); })) {
        vh.warnings.push_back(name + ": \"Off Centre midslice(ap,fh,rl) [mm]\" is not three numbers: \"" + off->second + "\": the volume's position is left out");
        return std::nullopt;
    }
    std::array<double, 3> o{-(*c)[2], -(*c)[0], (*c)[1]};
    for (std::size_t j = 0; j < 3; ++j)
        for (std::size_t r = 0; r < 3; ++r) o[r] -= (*vh.patient_axes)[j][r] * vh.spacing[j] * static_cast<double>(vh.dims[j] - 1) / 2;
    return o;
}

// The REC beside `par`: its extension's letters mapped P->R, A->E, R->C keeping their case,
// then .REC, then .rec (nibabel accepts either case).
Bytes load_rec(const std::string& name, const DataFileLoader& load) {
    std::string base = name.substr(name.find_last_of('/') + 1);
    std::string ext;
    if (base.size() >= 4 && base[base.size() - 4] == '.') {
        ext = base.substr(base.size() - 3);
        base.resize(base.size() - 4);
    }
    std::vector<std::string> candidates;
    if (text::lower(ext) == "par") {
        std::string mapped = ext;
        const char to[] = "rec";
        for (std::size_t i = 0; i < 3; ++i) mapped[i] = std::islower(static_cast<unsigned char>(ext[i])) ? to[i] : static_cast<char>(std::toupper(to[i]));
        candidates.push_back(base + "." + mapped);
    }
    for (const char* e : {".REC", ".rec"})
        if (std::find(candidates.begin(), candidates.end(), base + e) == candidates.end()) candidates.push_back(base + e);
    std::optional<InputError> first;  // what to report: the most likely name's failure
    for (const std::string& c : candidates) {
        try {
            return load(c);
        } catch (const InputError& e) {
            if (!first) first = e;
        }
    }
    throw *first;
}

}  // namespace

Volume read_parrec(ByteView file, const std::string& name, const DataFileLoader& load, const Progress& progress, std::int64_t frame) {
    const ParHeader h = parse_par(as_text(file), name);
    check_counts(h, name);
    const std::int64_t max_slices = general_int(h, "Max. number of slices/locations", name);
    if (max_slices < 1 || max_slices > (1 << 20)) throw InputError(name + ": invalid \"Max. number of slices/locations\" " + std::to_string(max_slices));

    // Volumes: the n-th repeat of a slice number belongs to volume n (nibabel's vol_numbers);
    // every volume must hold each slice 1..max exactly once.
    std::map<std::int64_t, std::int64_t> seen;
    std::vector<std::vector<std::size_t>> volumes;  // per volume, per slice number - 1: the image line
    for (std::size_t i = 0; i < h.images.size(); ++i) {
        const std::int64_t s = h.images[i].slice;
        if (s < 1 || s > max_slices)
            throw InputError(name + ": slice number " + std::to_string(s) + " outside 1.." + std::to_string(max_slices));
        const std::int64_t v = seen[s]++;
        if (v == static_cast<std::int64_t>(volumes.size())) {
            // Every volume is whole (checked below), so there are at most lines / slices of them.
            if ((volumes.size() + 1) * static_cast<std::size_t>(max_slices) > h.images.size())
                throw InputError(name + ": volume " + std::to_string(volumes.size() + 1) + " is missing slices (a truncated recording); nibabel refuses it too");
            volumes.emplace_back(static_cast<std::size_t>(max_slices), h.images.size());
        }
        volumes[static_cast<std::size_t>(v)][static_cast<std::size_t>(s - 1)] = i;
    }
    for (std::size_t v = 0; v < volumes.size(); ++v)
        for (std::size_t line : volumes[v])
            if (line == h.images.size())
                throw InputError(name + ": volume " + std::to_string(v + 1) + " is missing slices (a truncated recording); nibabel refuses it too");
    const auto frames = static_cast<std::int64_t>(volumes.size());

    VolumeHeader vh;
    vh.format = "parrec";
    check_frame(frame, frames, name, vh.warnings);
    const std::int64_t bits = unique_property(h, "image pixel size", [](const ImageLine& im) { return im.bits; }, name);
    if (bits != 8 && bits != 16) throw InputError(name + ": " + std::to_string(bits) + "-bit images are not supported (8 and 16 are)");
    vh.type = bits == 8 ? ScalarType::u8 : ScalarType::u16;
    vh.dims = {unique_property(h, "recon resolution", [](const ImageLine& im) { return im.recon_x; }, name),
               unique_property(h, "recon resolution", [](const ImageLine& im) { return im.recon_y; }, name), max_slices};
    vh.spacing = {unique_property(h, "pixel spacing", [](const ImageLine& im) { return im.spacing_x; }, name),
                  unique_property(h, "pixel spacing", [](const ImageLine& im) { return im.spacing_y; }, name),
                  unique_property(h, "slice thickness", [](const ImageLine& im) { return im.thickness; }, name) +
                      unique_property(h, "slice gap", [](const ImageLine& im) { return im.gap; }, name)};
    sanitize_spacing(vh, name);
    const std::int64_t orientation = unique_property(h, "slice orientation", [](const ImageLine& im) { return im.orientation; }, name);
    if (orientation < 1 || orientation > 3) throw InputError(name + ": unknown slice orientation " + std::to_string(orientation) + " (1, 2 or 3)");
    const auto angulation = h.general.find("Angulation midslice(ap,fh,rl)[degr]");
    if (angulation == h.general.end()) throw InputError(name + ": the PAR header has no \"Angulation midslice(ap,fh,rl)[degr]\"");
    const auto angles = text::parse_doubles(angulation->second, 3);
    if (!angles || !std::all_of(angles->begin(), angles->end(), [](double a) { return std::isfinite(a); }))
        throw InputError(name + ": \"Angulation midslice(ap,fh,rl)[degr]\" is not three numbers: \"" + angulation->second + "\"");
    vh.patient_axes = par_axes(orientation, {(*angles)[0], (*angles)[1], (*angles)[2]});
    if (!vh.patient_axes) vh.warnings.push_back(name + ": the angulation gives no orientation: the volume is shown unoriented");
    vh.origin = par_origin(h, vh, name);

    const std::size_t volume_bytes = checked_payload_bytes(vh, name);
    const std::size_t image_bytes = volume_bytes / static_cast<std::size_t>(max_slices);
    if (static_cast<long double>(image_bytes) * static_cast<long double>(h.images.size()) > 1e15L) throw InputError(name + ": REC size overflows");
    progress.throw_if_cancelled("reading " + name);
    const Bytes rec = load_rec(name, load);
    const std::size_t expected = image_bytes * h.images.size();
    if (rec.size() < expected)
        throw InputError(name + ": its REC data is truncated: " + std::to_string(rec.size()) + " bytes, the PAR header describes " + std::to_string(expected));

    const std::vector<std::size_t>& lines = volumes[static_cast<std::size_t>(frame)];
    Bytes payload(volume_bytes);
    bool uniform = true;
    for (std::size_t s = 0; s < lines.size(); ++s) {
        const ImageLine& im = h.images[lines[s]];
        uniform = uniform && im.slope != 0 && im.slope == h.images[lines[0]].slope && im.intercept == h.images[lines[0]].intercept;
        std::copy_n(rec.begin() + static_cast<std::ptrdiff_t>(lines[s] * image_bytes), image_bytes, payload.begin() + static_cast<std::ptrdiff_t>(s * image_bytes));
    }
    if (uniform) {
        // One rescale for the volume: make_volume applies it (integral rescales stay integral).
        vh.slope = h.images[lines[0]].slope;
        vh.intercept = h.images[lines[0]].intercept;
        Volume v = make_volume(std::move(vh), std::move(payload), name);
        v.frame = frame;
        v.frames = frames;
        return v;
    }
    // A rescale per image (phantom_varscale): values in float, within the size limits as floats.
    const std::size_t per_image = image_bytes / scalar_size(vh.type);
    const ScalarType stored = vh.type;
    vh.type = ScalarType::f32;
    Bytes scaled(checked_payload_bytes(vh, name));
    for (std::size_t s = 0; s < lines.size(); ++s) {
        const ImageLine& im = h.images[lines[s]];
        for (std::size_t p = 0; p < per_image; ++p) {
            const std::size_t i = s * per_image + p;
            const double pv = stored == ScalarType::u8 ? static_cast<double>(static_cast<std::uint8_t>(payload[i]))
                                                        : static_cast<double>(load_le<std::uint16_t>(payload.data() + 2 * i));
            if (!store_scalar(pv * im.slope + im.intercept, ScalarType::f32, scaled.data() + 4 * i))
                throw InputError(name + ": rescaled value out of float range in slice " + std::to_string(s + 1));
        }
    }
    Volume v = make_volume(std::move(vh), std::move(scaled), name);
    v.frame = frame;
    v.frames = frames;
    return v;
}

}  // namespace vistf::io
