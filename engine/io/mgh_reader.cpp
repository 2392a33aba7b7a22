// FreeSurfer MGH (.mgh) and its gzip'd form MGZ (.mgz), as FreeSurfer's mghformat describes:
// a big-endian header (version 1; width, height, depth, frames, type, dof; a flag saying
// whether spacing and the direction cosines are valid), the voxels at byte 284 with x
// fastest, frame after frame, then optional tags (ignored here). With that flag set, the
// header's direction cosines (Mdc, one RAS+ unit vector per grid axis), spacing (delta) and
// c_ras (the RAS+ position of the volume's centre) place the grid as FreeSurfer and nibabel
// do: grid axis j is the column Mdc_j * delta_j, and voxel (0,0,0) lies at
// c_ras - sum_j Mdc_j * delta_j * dims_j / 2. Like a NIfTI sform, the columns give the
// spacing (their lengths: delta where Mdc is unit, as FreeSurfer writes it) and the axes.
#include <bit>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "engine/io/payload.hpp"
#include "engine/io/readers.hpp"
#include "engine/util/errors.hpp"
#include "engine/volume/patient_axes.hpp"

namespace vistf::io {

namespace {

constexpr std::size_t kMghHeader = 284;

std::optional<ScalarType> mgh_type(std::int32_t code) {
    switch (code) {
        case 0: return ScalarType::u8;   // MRI_UCHAR
        case 1: return ScalarType::i32;  // MRI_INT
        case 3: return ScalarType::f32;  // MRI_FLOAT
        case 4: return ScalarType::i16;  // MRI_SHORT
        default: return std::nullopt;
    }
}

template <class T>
T load_be(ByteView b, std::size_t offset) {
    if constexpr (std::endian::native == std::endian::big) return load_le<T>(b.data() + offset);
    else return load_swapped<T>(b.data() + offset);
}

}  // namespace

Volume read_mgh(ByteView file, const std::string& name, const Progress& progress, std::int64_t frame) {
    Bytes inflated;
    const bool gz = is_gzip(file);
    ByteView bytes = file;
    if (gz) {
        inflated = inflate(file, kMghHeader, name, /*allow_short=*/true, progress);
        bytes = inflated;
    }
    if (bytes.size() < kMghHeader)
        throw InputError(name + ": too short for an MGH header (" + std::to_string(bytes.size()) + " of 284 bytes)");
    const std::int32_t version = load_be<std::int32_t>(bytes, 0);
    if (version != 1) throw InputError(name + ": not an MGH file (version field is " + std::to_string(version) + ", expected 1)");

    VolumeHeader vh;
    vh.format = gz ? "mgz" : "mgh";
    vh.big_endian = true;
    for (int a = 0; a < 3; ++a) {
        const std::int32_t d = load_be<std::int32_t>(bytes, 4 + 4 * static_cast<std::size_t>(a));
        if (d < 1) throw InputError(name + ": invalid dimension " + std::to_string(a) + " = " + std::to_string(d));
        vh.dims[static_cast<std::size_t>(a)] = d;
    }
    const std::int32_t frames = load_be<std::int32_t>(bytes, 16);
    if (frames < 1) throw InputError(name + ": invalid frame count " + std::to_string(frames));
    check_frame(frame, frames, name, vh.warnings);
    const std::int32_t type_code = load_be<std::int32_t>(bytes, 20);
    const auto type = mgh_type(type_code);
    if (!type) throw InputError(name + ": unsupported MGH type " + std::to_string(type_code) + " (uchar 0, int 1, float 3, short 4)");
    vh.type = *type;
    // Spacing is valid only with goodRASFlag set; FreeSurfer then also gives direction cosines.
    if (load_be<std::int16_t>(bytes, 28) > 0) {
        PatientAxes columns{};  // Mdc rows x_r x_a x_s, y_r y_a y_s, z_r z_a z_s, times delta
        std::array<double, 3> c_ras{};
        for (std::size_t a = 0; a < 3; ++a) {
            const double delta = load_be<float>(bytes, 30 + 4 * a);
            for (std::size_t r = 0; r < 3; ++r) columns[a][r] = load_be<float>(bytes, 42 + 12 * a + 4 * r) * delta;
            c_ras[a] = load_be<float>(bytes, 78 + 4 * a);
            const double norm = std::sqrt(columns[a][0] * columns[a][0] + columns[a][1] * columns[a][1] + columns[a][2] * columns[a][2]);
            vh.spacing[a] = std::isfinite(norm) && norm > 0 ? norm : delta;  // no direction: delta alone, unoriented below
        }
        sanitize_spacing(vh, name);
        vh.patient_axes = normalized_axes(columns);
        if (!vh.patient_axes) {
            vh.warnings.push_back(name + ": the direction cosines give no orientation (zero, not finite or not independent): the volume is shown unoriented");
        } else if (std::isfinite(c_ras[0]) && std::isfinite(c_ras[1]) && std::isfinite(c_ras[2])) {
            std::array<double, 3> o = c_ras;
            for (std::size_t a = 0; a < 3; ++a)
                for (std::size_t r = 0; r < 3; ++r) o[r] -= columns[a][r] * static_cast<double>(vh.dims[a]) / 2;
            vh.origin = o;
        }
    }
    const std::size_t payload_bytes = checked_payload_bytes(vh, name);  // one frame
    if (static_cast<double>(payload_bytes) * static_cast<double>(frame + 1) > 1e15) throw InputError(name + ": frame offset overflows");
    const std::size_t start = kMghHeader + payload_bytes * static_cast<std::size_t>(frame);
    if (gz) {
        inflated = inflate(file, start + payload_bytes, name, /*allow_short=*/true, progress);
        bytes = inflated;
    }
    if (bytes.size() < start + payload_bytes)
        throw InputError(name + ": voxel data is truncated: " + std::to_string(bytes.size() > start ? bytes.size() - start : 0) + " bytes, expected " +
                         std::to_string(payload_bytes) + (frame ? " for frame " + std::to_string(frame) : ""));
    Bytes payload(bytes.begin() + static_cast<std::ptrdiff_t>(start), bytes.begin() + static_cast<std::ptrdiff_t>(start + payload_bytes));
    Volume v = make_volume(std::move(vh), std::move(payload), name);
    v.frame = frame;
    v.frames = frames;
    return v;
}

}  // namespace vistf::io
