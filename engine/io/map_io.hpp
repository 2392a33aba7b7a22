#pragma once
// 2-D float maps (histograms, U-matrices) in and out: 16-bit grey PNG (value = level / 65535),
// float CSV (one row per line, comma or whitespace separated, "nan" allowed), and NumPy
// .npy (2-D, little-endian <f4 or <f8, C order). Bad files give an InputError naming them.
#include <filesystem>
#include <string>
#include <vector>

#include "engine/io/bytes.hpp"

namespace vistf::io {

struct Map2D {
    int width = 0, height = 0;
    std::vector<float> values;  ///< row-major, row 0 first
};

Map2D read_map(const std::filesystem::path& path);
Map2D parse_npy(ByteView bytes, const std::string& name);
Map2D parse_csv_map(std::string_view text, const std::string& name);

/// Writes a C-order float32 .npy (atomically).
void write_npy(const std::filesystem::path& path, const Map2D& map);
/// Integer labels as CSV, one row per line (atomically).
void write_label_csv(const std::filesystem::path& path, int width, int height, const std::vector<int>& labels);

}  // namespace vistf::io
