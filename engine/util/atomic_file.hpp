#pragma once
// Outputs are never half-written: write to a temporary name beside the target, then rename.
#include <filesystem>
#include <span>
#include <string_view>

namespace vistf {

/// Writes `bytes` to `path` atomically. On failure the target is untouched and a
/// vistf::Error (exit 1) naming the path is thrown.
void write_file_atomically(const std::filesystem::path& path, std::span<const std::byte> bytes);
void write_file_atomically(const std::filesystem::path& path, std::string_view text);

}  // namespace vistf
