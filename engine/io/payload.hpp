#pragma once
// What every reader agrees on: a parsed header (grid, type, byte order, rescale) and the
// checks that turn header + payload bytes into a Volume, or a clear InputError.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "engine/io/bytes.hpp"
#include "engine/volume/volume.hpp"

namespace vistf::io {

struct VolumeHeader {
    std::array<std::int64_t, 3> dims{0, 0, 0};
    std::array<double, 3> spacing{1, 1, 1};
    ScalarType type = ScalarType::u8;
    bool big_endian = false;
    double slope = 1;      ///< value = stored * slope + intercept
    double intercept = 0;
    std::string format;
    std::vector<std::string> warnings;
    std::optional<std::array<std::array<double, 3>, 3>> patient_axes;  ///< as Volume::patient_axes
    std::optional<std::array<double, 3>> origin;                       ///< as Volume::origin; set only with patient_axes
};

/// Largest volume we will allocate, in bytes (default: this machine's physical memory).
std::size_t max_volume_bytes();
void set_max_volume_bytes(std::size_t bytes);

/// Validates dims (each >= 1, product without overflow, fits in memory) and returns the
/// payload size in bytes. Throws InputError naming `name`.
std::size_t checked_payload_bytes(const VolumeHeader& h, const std::string& name);

/// Replaces non-positive or non-finite spacings by 1 with a warning.
void sanitize_spacing(VolumeHeader& h, const std::string& name);

/// Builds the volume: checks the payload size, converts byte order, rejects NaN/Inf and
/// applies the rescale (integral rescales stay integral where the range fits, else f32).
Volume make_volume(VolumeHeader h, Bytes payload, const std::string& name);

std::string format_bytes(double bytes);

/// Checks `frame` (--frame) against the `frames` volumes a file holds (InvalidParameter
/// "frame"), and warns when a file of several is read at its first, the default.
void check_frame(std::int64_t frame, std::int64_t frames, const std::string& name, std::vector<std::string>& warnings);

/// The payload bytes of all `frames` volumes of `h`'s grid: checked as checked_payload_bytes.
std::size_t checked_frames_bytes(const VolumeHeader& h, std::int64_t frames, const std::string& name);

/// Of a 4-D payload of sizes `s` (axis 0 fastest), the 3-D volume at index `frame` along
/// `axis`, the other three axes kept in their order; `elem` bytes per value. Throws
/// InputError (truncated) when `all` is shorter than the whole array.
Bytes take_frame(const Bytes& all, const std::array<std::int64_t, 4>& s, int axis, std::int64_t frame, std::size_t elem, const std::string& name);

/// Stores `v` as one value of type `t` at `out` (integers truncate toward zero, as a cast).
/// Returns false, writing nothing, when `v` is not representable (NaN, or out of range
/// for an integer type): callers report that as bad input instead of invoking UB.
bool store_scalar(double v, ScalarType t, std::byte* out);

}  // namespace vistf::io
