// NIfTI-1 (.nii, .nii.gz, and .hdr/.img pairs). Layout per nifti1.h (348-byte header).
#include <cmath>
#include <cstdint>
#include <string>

#include "engine/io/payload.hpp"
#include "engine/io/readers.hpp"
#include "engine/util/errors.hpp"

namespace vistf::io {

namespace {

constexpr std::size_t kHeaderSize = 348;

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

}  // namespace

Volume read_nifti(ByteView file, const std::string& name, const DataFileLoader& load, const Progress& progress) {
    Bytes inflated;
    const bool gz = is_gzip(file);
    ByteView bytes = file;
    if (gz) {
        inflated = inflate(file, kHeaderSize, name, /*allow_short=*/true, progress);
        bytes = inflated;
    }
    if (bytes.size() < kHeaderSize)
        throw InputError(name + ": too short for a NIfTI-1 header (" + std::to_string(bytes.size()) + " of 348 bytes)");

    const std::int32_t sizeof_hdr = load_le<std::int32_t>(bytes.data());
    bool swapped = false;
    if (sizeof_hdr != 348) {
        if (load_swapped<std::int32_t>(bytes.data()) == 348) swapped = true;
        else if (sizeof_hdr == 540 || load_swapped<std::int32_t>(bytes.data()) == 540)
            throw InputError(name + ": NIfTI-2 files are not supported (convert to NIfTI-1)");
        else
            throw InputError(name + ": not a NIfTI-1 file (header size field is " + std::to_string(sizeof_hdr) + ", expected 348)");
    }
    const HeaderView h(bytes, swapped);
    const std::string_view magic = h.chars(344, 4);
    const bool single_file = magic == std::string_view("n+1\0", 4);
    const bool pair = magic == std::string_view("ni1\0", 4);
    if (!single_file && !pair) throw InputError(name + ": wrong NIfTI magic (expected \"n+1\" or \"ni1\")");

    VolumeHeader vh;
    vh.format = "nifti";
    vh.big_endian = swapped;
    const std::int16_t ndim = h.get<std::int16_t>(40);
    if (ndim < 1 || ndim > 7) throw InputError(name + ": invalid dim[0] = " + std::to_string(ndim) + " (must be 1..7)");
    std::int64_t frames = 1;
    for (int i = 1; i <= 7; ++i) {
        const std::int64_t d = i <= ndim ? h.get<std::int16_t>(40 + 2 * i) : 1;
        if (d < 1) throw InputError(name + ": invalid dim[" + std::to_string(i) + "] = " + std::to_string(d));
        if (i <= 3) vh.dims[i - 1] = d;
        else frames *= d;
    }
    if (frames > 1)
        vh.warnings.push_back(name + ": has " + std::to_string(frames) + " volumes (4-D); using the first");

    const std::int16_t datatype = h.get<std::int16_t>(70);
    const auto type = nifti_type(datatype);
    if (!type)
        throw InputError(name + ": unsupported NIfTI datatype " + std::to_string(datatype) + " (" + nifti_type_name(datatype) + ")");
    vh.type = *type;
    const std::int16_t bitpix = h.get<std::int16_t>(72);
    if (bitpix != 0 && static_cast<std::size_t>(bitpix) != 8 * scalar_size(vh.type))
        vh.warnings.push_back(name + ": bitpix " + std::to_string(bitpix) + " disagrees with datatype; using the datatype");

    // Spacing: the sform's column norms when present (as nibabel prefers), else pixdim.
    const std::int16_t sform_code = h.get<std::int16_t>(254);
    if (sform_code > 0) {
        for (int j = 0; j < 3; ++j) {
            double s2 = 0;
            for (int row = 0; row < 3; ++row) {
                const double m = h.get<float>(280 + 16 * row + 4 * j);
                s2 += m * m;
            }
            vh.spacing[j] = std::sqrt(s2);
        }
    } else {
        for (int j = 0; j < 3; ++j) vh.spacing[j] = std::fabs(h.get<float>(80 + 4 * j));
    }
    for (int j = ndim; j < 3; ++j) vh.spacing[j] = 1;  // axes the file does not have

    const float slope = h.get<float>(112), inter = h.get<float>(116);
    if (std::isfinite(slope) && slope != 0) {
        vh.slope = slope;
        vh.intercept = std::isfinite(inter) ? inter : 0.0;
    }

    const float vox_offset_f = h.get<float>(108);
    if (!std::isfinite(vox_offset_f) || vox_offset_f < 0 || vox_offset_f > 1e12f)
        throw InputError(name + ": invalid vox_offset " + std::to_string(vox_offset_f));
    const std::size_t payload_bytes = checked_payload_bytes(vh, name);

    if (pair) {
        // .hdr/.img: voxels live in the .img next to the header, at vox_offset.
        std::string img = name;
        const auto dot = img.rfind(".hdr");
        img = dot != std::string::npos ? img.substr(0, dot) + ".img" : img + ".img";
        const std::string img_name = img.substr(img.find_last_of('/') + 1);
        Bytes data = load(img_name);
        if (is_gzip(data)) data = inflate(data, static_cast<std::size_t>(vox_offset_f) + payload_bytes, img, true, progress);
        const std::size_t off = static_cast<std::size_t>(vox_offset_f);
        if (data.size() < off) throw InputError(img + ": shorter than vox_offset");
        return make_volume(std::move(vh), Bytes(data.begin() + static_cast<std::ptrdiff_t>(off), data.end()), img);
    }
    const std::size_t offset = static_cast<std::size_t>(vox_offset_f);
    if (offset < kHeaderSize) throw InputError(name + ": vox_offset " + std::to_string(offset) + " lies inside the header");
    if (gz) {
        inflated = inflate(file, offset + payload_bytes, name, /*allow_short=*/true, progress);
        bytes = inflated;
    }
    if (bytes.size() < offset + payload_bytes)
        throw InputError(name + ": voxel data is truncated: " + std::to_string(bytes.size() > offset ? bytes.size() - offset : 0) +
                         " bytes, expected " + std::to_string(payload_bytes));
    Bytes payload(bytes.begin() + static_cast<std::ptrdiff_t>(offset),
                  bytes.begin() + static_cast<std::ptrdiff_t>(offset + payload_bytes));
    return make_volume(std::move(vh), std::move(payload), name);
}

}  // namespace vistf::io
