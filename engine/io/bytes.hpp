#pragma once
// Byte-level helpers shared by the volume readers: whole-file reads, zlib/gzip inflation
// with an output cap (so a header cannot make us allocate more than it promised), base64,
// and byte swapping. Every failure is an InputError naming `name`.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

#include "engine/util/progress.hpp"
#include <vector>

namespace vistf::io {

using Bytes = std::vector<std::byte>;
using ByteView = std::span<const std::byte>;

Bytes read_file(const std::filesystem::path& path);
bool is_gzip(ByteView b);
inline std::string_view as_text(ByteView b) { return {reinterpret_cast<const char*>(b.data()), b.size()}; }
/// A view of a temporary buffer (e.g. `as_text(read_file(p))`) would dangle: name it first.
std::string_view as_text(Bytes&&) = delete;

/// Inflates gzip (any number of members) or zlib data, stopping after `max_out` bytes.
/// Throws on corrupt data or on a stream that ends early while fewer than `max_out`
/// bytes were produced, unless `allow_short` is set (the caller then checks the size).
Bytes inflate(ByteView in, std::size_t max_out, const std::string& name, bool allow_short = false, const Progress& progress = Progress::none());

Bytes base64_decode(std::string_view text, const std::string& name);

/// Reverses the byte order of each `elem_size`-byte element in place.
void swap_bytes(std::span<std::byte> data, std::size_t elem_size);

template <class T>
T load_le(const std::byte* p) {
    T v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
template <class T>
T load_swapped(const std::byte* p) {
    std::byte tmp[sizeof(T)];
    for (std::size_t i = 0; i < sizeof(T); ++i) tmp[i] = p[sizeof(T) - 1 - i];
    T v;
    std::memcpy(&v, tmp, sizeof v);
    return v;
}

}  // namespace vistf::io
