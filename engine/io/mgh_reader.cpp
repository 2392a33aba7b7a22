// FreeSurfer MGH (.mgh) and its gzip'd form MGZ (.mgz), as FreeSurfer's mghformat describes:
// a big-endian header (version 1; width, height, depth, frames, type, dof; a flag saying
// whether spacing and the direction cosines are valid), the voxels at byte 284 with x
// fastest, frame after frame, then optional tags (ignored here).
#include <bit>
#include <cstdint>
#include <optional>
#include <string>

#include "engine/io/payload.hpp"
#include "engine/io/readers.hpp"
#include "engine/util/errors.hpp"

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
        for (int a = 0; a < 3; ++a) vh.spacing[static_cast<std::size_t>(a)] = load_be<float>(bytes, 30 + 4 * static_cast<std::size_t>(a));
        sanitize_spacing(vh, name);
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
