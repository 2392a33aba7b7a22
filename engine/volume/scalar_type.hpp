#pragma once
// Voxel scalar types a volume can be stored in, and their properties.
#include <cstddef>
#include <optional>
#include <string_view>

namespace vistf {

enum class ScalarType { u8, i8, u16, i16, u32, i32, f32, f64 };

std::size_t scalar_size(ScalarType t);
bool is_float(ScalarType t);
bool is_signed(ScalarType t);
/// Short name used in reports and on the command line: "u8", "i16", "f32", ...
std::string_view scalar_name(ScalarType t);
/// Accepts our short names plus common spellings ("uint8", "short", "float", ...).
std::optional<ScalarType> parse_scalar_type(std::string_view name);
/// Smallest of lowest/highest representable values, as double (exact for all but 64-bit).
double scalar_lowest(ScalarType t);
double scalar_highest(ScalarType t);

}  // namespace vistf
