// NIfTI-1 and NIfTI-2 (.nii, .nii.gz, and .hdr/.img pairs), both byte orders, and Analyze 7.5
// (a .hdr/.img pair whose 348-byte header has no NIfTI magic: the same fields; SPM's scale
// factor sits where NIfTI keeps scl_slope). Layouts per
// nifti1.h (348-byte header) and nifti2.h (540 bytes: int64 dims, doubles); the same rules
// for spacing (sform column norms, else pixdim), scaling and 4-D files apply to both.
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <cstdint>
#include <string>

#include "engine/io/payload.hpp"
#include "engine/io/readers.hpp"
#include "engine/volume/patient_axes.hpp"
#include "engine/util/errors.hpp"

namespace vistf::io {

namespace {

constexpr std::size_t kHeaderSize = 348, kHeader2Size = 540;

class HeaderView {
public:
    HeaderView(ByteView b, bool swapped) : b_(b), swapped_(swapped) {}
    template <class T>
    T get(std::size_t offset) const { return swapped_ ? load_swapped<T>(b_.data() + offset) : load_le<T>(b_.data() + offset); }
    std::string_view chars(std::size_t offset, std::size_t n) const { return as_text(b_.subspan(offset, n)); }

private:
    ByteView b_;
    bool swapped_;
};

std::optional<ScalarType> nifti_type(std::int16_t code) {
    switch (code) {
        case 2: return ScalarType::u8;
        case 4: return ScalarType::i16;
        case 8: return ScalarType::i32;
        case 16: return ScalarType::f32;
        case 64: return ScalarType::f64;
        case 256: return ScalarType::i8;
        case 512: return ScalarType::u16;
        case 768: return ScalarType::u32;
        default: return std::nullopt;
    }
}

std::string nifti_type_name(std::int16_t code) {
    switch (code) {
        case 1: return "binary";
        case 32: return "complex64";
        case 128: return "rgb24";
        case 1024: return "int64";
        case 1280: return "uint64";
        case 1536: return "float128";
        case 1792: return "complex128";
        case 2048: return "complex256";
        case 2304: return "rgba32";
        default: return "unknown";
    }
}

// The header fields vistf uses, from either version.
struct NiftiFields {
    std::size_t header_size = 348;
    bool swapped = false, single_file = true;
    bool analyze = false;  ///< Analyze 7.5: a .hdr without NIfTI magic
    int orient = 0;        ///< Analyze's hist.orient
    std::int64_t ndim = 0;
    std::array<std::int64_t, 7> dim{};
    std::int16_t datatype = 0, bitpix = 0;
    std::array<double, 3> pixdim{};
    double vox_offset = 0, slope = 0, inter = 0;
    int sform_code = 0, qform_code = 0;
    std::array<double, 12> srow{};
    std::array<double, 3> quatern{};  ///< b, c, d
    std::array<double, 3> qoffset{};  ///< x, y, z: the qform's translation (mm)
    double qfac = 1;                  ///< pixdim[0]: -1 flips the third axis
};

NiftiFields nifti1_fields(ByteView bytes, bool swapped, const std::string& name) {
    const HeaderView h(bytes, swapped);
    NiftiFields f;
    f.swapped = swapped;
    const std::string_view magic = h.chars(344, 4);
    f.single_file = magic == std::string_view("n+1\0", 4);
    if (!f.single_file && magic != std::string_view("ni1\0", 4)) {
        // NIfTI-1's ancestor: the same 348 bytes without magic, always a .hdr/.img pair.
        const bool hdr_name = name.size() >= 4 && (name.compare(name.size() - 4, 4, ".hdr") == 0 || name.compare(name.size() - 4, 4, ".HDR") == 0);
        if (!hdr_name) throw InputError(name + ": wrong NIfTI magic (expected \"n+1\" or \"ni1\")");
        f.analyze = true;
        f.orient = static_cast<unsigned char>(bytes[252]);
    }
    f.ndim = h.get<std::int16_t>(40);
    for (int i = 0; i < 7; ++i) f.dim[i] = h.get<std::int16_t>(42 + 2 * i);
    f.datatype = h.get<std::int16_t>(70);
    f.bitpix = h.get<std::int16_t>(72);
    for (int j = 0; j < 3; ++j) f.pixdim[j] = h.get<float>(80 + 4 * j);
    f.vox_offset = h.get<float>(108);
    f.slope = h.get<float>(112);
    f.inter = h.get<float>(116);
    f.sform_code = h.get<std::int16_t>(254);
    for (int k = 0; k < 12; ++k) f.srow[k] = h.get<float>(280 + 4 * k);
    if (!f.analyze) {
        f.qform_code = h.get<std::int16_t>(252);
        for (int k = 0; k < 3; ++k) f.quatern[k] = h.get<float>(256 + 4 * k);
        for (int k = 0; k < 3; ++k) f.qoffset[k] = h.get<float>(268 + 4 * k);
        f.qfac = h.get<float>(76) < 0 ? -1 : 1;
    }
    return f;
}

// NIfTI-2 (nifti2.h): 540 bytes, int64 dims and offset, double pixdim, scaling and srow.
NiftiFields nifti2_fields(ByteView bytes, bool swapped, const std::string& name) {
    const HeaderView h(bytes, swapped);
    NiftiFields f;
    f.header_size = 540;
    f.swapped = swapped;
    const std::string_view magic = h.chars(4, 8);
    f.single_file = magic == std::string_view("n+2\0\r\n\032\n", 8);
    if (!f.single_file && magic != std::string_view("ni2\0\r\n\032\n", 8))
        throw InputError(name + ": wrong NIfTI-2 magic (expected \"n+2\" or \"ni2\" followed by \\r\\n\\032\\n)");
    f.datatype = h.get<std::int16_t>(12);
    f.bitpix = h.get<std::int16_t>(14);
    f.ndim = h.get<std::int64_t>(16);
    for (int i = 0; i < 7; ++i) f.dim[i] = h.get<std::int64_t>(24 + 8 * i);
    for (int j = 0; j < 3; ++j) f.pixdim[j] = h.get<double>(112 + 8 * j);
    const std::int64_t offset = h.get<std::int64_t>(168);
    f.vox_offset = static_cast<double>(offset);
    f.slope = h.get<double>(176);
    f.inter = h.get<double>(184);
    f.sform_code = h.get<std::int32_t>(348);
    for (int k = 0; k < 12; ++k) f.srow[k] = h.get<double>(400 + 8 * k);
    f.qform_code = h.get<std::int32_t>(344);
    for (int k = 0; k < 3; ++k) f.quatern[k] = h.get<double>(352 + 8 * k);
    for (int k = 0; k < 3; ++k) f.qoffset[k] = h.get<double>(376 + 8 * k);
    f.qfac = h.get<double>(104) < 0 ? -1 : 1;
    return f;
}

// The grid axes' RAS+ directions: the sform's columns when it is set (as nibabel prefers),
// else the qform's rotation (quaternion b, c, d; qfac flips the third axis).
std::optional<PatientAxes> nifti_patient_axes(const NiftiFields& f) {
    PatientAxes c{};
    if (f.sform_code > 0) {
        for (std::size_t j = 0; j < 3; ++j)
            for (std::size_t r = 0; r < 3; ++r) c[j][r] = f.srow[4 * r + j];
        return normalized_axes(c);
    }
    if (f.qform_code <= 0) return std::nullopt;
    const double b = f.quatern[0], q = f.quatern[1], d = f.quatern[2];
    const double a = std::sqrt(std::max(0.0, 1 - b * b - q * q - d * d));
    const double r[3][3] = {{a * a + b * b - q * q - d * d, 2 * (b * q - a * d), 2 * (b * d + a * q)},
                            {2 * (b * q + a * d), a * a + q * q - b * b - d * d, 2 * (q * d - a * b)},
                            {2 * (b * d - a * q), 2 * (q * d + a * b), a * a + d * d - q * q - b * b}};
    for (std::size_t j = 0; j < 3; ++j)
        for (std::size_t row = 0; row < 3; ++row) c[j][row] = r[row][j] * (j == 2 ? f.qfac : 1);
    return normalized_axes(c);
}

// The centre of voxel (0, 0, 0) in RAS+ mm, from the transform nifti_patient_axes takes: the
// sform's translation column, else the qform's offsets; nullopt with neither, or when it is
// not finite.
std::optional<std::array<double, 3>> nifti_origin(const NiftiFields& f) {
    std::array<double, 3> o{};
    if (f.sform_code > 0) o = {f.srow[3], f.srow[7], f.srow[11]};
    else if (f.qform_code > 0) o = f.qoffset;
    else return std::nullopt;
    for (const double x : o)
        if (!std::isfinite(x)) return std::nullopt;
    return o;
}

}  // namespace

Volume read_nifti(ByteView file, const std::string& name, const DataFileLoader& load, const Progress& progress, std::int64_t frame) {
    Bytes inflated;
    const bool gz = is_gzip(file);
    ByteView bytes = file;
    if (gz) {
        inflated = inflate(file, kHeader2Size, name, /*allow_short=*/true, progress);
        bytes = inflated;
    }
    if (bytes.size() < kHeaderSize)
        throw InputError(name + ": too short for a NIfTI-1 header (" + std::to_string(bytes.size()) + " of 348 bytes)");

    const std::int32_t sizeof_hdr = load_le<std::int32_t>(bytes.data()), swapped_size = load_swapped<std::int32_t>(bytes.data());
    NiftiFields f;
    if (sizeof_hdr == 348 || swapped_size == 348) {
        f = nifti1_fields(bytes, sizeof_hdr != 348, name);
    } else if (sizeof_hdr == 540 || swapped_size == 540) {
        if (bytes.size() < kHeader2Size)
            throw InputError(name + ": too short for a NIfTI-2 header (" + std::to_string(bytes.size()) + " of 540 bytes)");
        f = nifti2_fields(bytes, sizeof_hdr != 540, name);
    } else {
        throw InputError(name + ": not a NIfTI file (header size field is " + std::to_string(sizeof_hdr) + ", expected 348 or 540)");
    }

    VolumeHeader vh;
    vh.format = f.analyze ? "analyze" : f.header_size == 540 ? "nifti2" : "nifti";
    if (f.analyze)
        vh.warnings.push_back(name + ": Analyze 7.5 (no NIfTI magic): its orientation is ambiguous (orient = " + std::to_string(f.orient) +
                              "); voxels are kept as stored, where nibabel and SPM assume radiological (LAS) order");
    vh.big_endian = f.swapped;
    const std::int64_t ndim = f.ndim;
    if (ndim < 1 || ndim > 7) throw InputError(name + ": invalid dim[0] = " + std::to_string(ndim) + " (must be 1..7)");
    std::int64_t frames = 1;
    for (int i = 1; i <= 7; ++i) {
        const std::int64_t d = i <= ndim ? f.dim[static_cast<std::size_t>(i - 1)] : 1;
        if (d < 1) throw InputError(name + ": invalid dim[" + std::to_string(i) + "] = " + std::to_string(d));
        if (i <= 3) vh.dims[static_cast<std::size_t>(i - 1)] = d;
        else if (frames <= (std::int64_t{1} << 40) / d) frames *= d;
    }
    check_frame(frame, frames, name, vh.warnings);

    const std::int16_t datatype = f.datatype;
    const auto type = nifti_type(datatype);
    if (!type)
        throw InputError(name + ": unsupported NIfTI datatype " + std::to_string(datatype) + " (" + nifti_type_name(datatype) + ")");
    vh.type = *type;
    const std::int16_t bitpix = f.bitpix;
    if (bitpix != 0 && static_cast<std::size_t>(bitpix) != 8 * scalar_size(vh.type))
        vh.warnings.push_back(name + ": bitpix " + std::to_string(bitpix) + " disagrees with datatype; using the datatype");

    // Spacing: the sform's column norms when present (as nibabel prefers), else pixdim.
    if (f.sform_code > 0) {
        for (int j = 0; j < 3; ++j) {
            double s2 = 0;
            for (int row = 0; row < 3; ++row) s2 += f.srow[static_cast<std::size_t>(4 * row + j)] * f.srow[static_cast<std::size_t>(4 * row + j)];
            vh.spacing[static_cast<std::size_t>(j)] = std::sqrt(s2);
        }
    } else {
        for (int j = 0; j < 3; ++j) vh.spacing[static_cast<std::size_t>(j)] = std::fabs(f.pixdim[static_cast<std::size_t>(j)]);
    }
    for (std::int64_t j = ndim; j < 3; ++j) vh.spacing[static_cast<std::size_t>(j)] = 1;  // axes the file does not have
    if (ndim >= 3) {
        vh.patient_axes = nifti_patient_axes(f);
        vh.origin = nifti_origin(f);
    }

    if (std::isfinite(f.slope) && f.slope != 0) {
        vh.slope = f.slope;
        vh.intercept = std::isfinite(f.inter) ? f.inter : 0.0;
    }
    const bool pair = !f.single_file;

    const double vox_offset_f = f.vox_offset;
    if (!std::isfinite(vox_offset_f) || vox_offset_f < 0 || vox_offset_f > 1e12)
        throw InputError(name + ": invalid vox_offset " + std::to_string(vox_offset_f));
    const std::size_t payload_bytes = checked_payload_bytes(vh, name);
    // The frame's voxels: frames follow each other, each payload_bytes long.
    if (static_cast<double>(payload_bytes) * static_cast<double>(frame + 1) > 1e15) throw InputError(name + ": frame offset overflows");
    const std::size_t skip = payload_bytes * static_cast<std::size_t>(frame);
    auto framed = [&](Volume v) {
        v.frame = frame;
        v.frames = frames;
        return v;
    };

    if (pair) {
        // .hdr/.img: voxels live in the .img next to the header, at vox_offset.
        std::string img = name;
        const auto dot = img.rfind(".hdr");
        img = dot != std::string::npos ? img.substr(0, dot) + ".img" : img + ".img";
        const std::string img_name = img.substr(img.find_last_of('/') + 1);
        Bytes data = load(img_name);
        const std::size_t off = static_cast<std::size_t>(vox_offset_f) + skip;
        if (is_gzip(data)) data = inflate(data, off + payload_bytes, img, true, progress);
        if (data.size() < off) throw InputError(img + ": shorter than vox_offset" + (frame ? " plus the frames before --frame" : ""));
        return framed(make_volume(std::move(vh), Bytes(data.begin() + static_cast<std::ptrdiff_t>(off), data.end()), img));
    }
    const std::size_t offset = static_cast<std::size_t>(vox_offset_f);
    if (offset < f.header_size) throw InputError(name + ": vox_offset " + std::to_string(offset) + " lies inside the header");
    const std::size_t start = offset + skip;
    if (gz) {
        inflated = inflate(file, start + payload_bytes, name, /*allow_short=*/true, progress);
        bytes = inflated;
    }
    if (bytes.size() < start + payload_bytes)
        throw InputError(name + ": voxel data is truncated: " + std::to_string(bytes.size() > start ? bytes.size() - start : 0) +
                         " bytes, expected " + std::to_string(payload_bytes) + (frame ? " for frame " + std::to_string(frame) : ""));
    Bytes payload(bytes.begin() + static_cast<std::ptrdiff_t>(start), bytes.begin() + static_cast<std::ptrdiff_t>(start + payload_bytes));
    return framed(make_volume(std::move(vh), std::move(payload), name));
}

}  // namespace vistf::io
