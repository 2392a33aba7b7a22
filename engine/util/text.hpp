#pragma once
// Strict text helpers for header parsing: whole-token number parsing (no trailing junk),
// splitting and trimming. Every parse function returns std::nullopt rather than guessing.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vistf::text {

std::string_view trim(std::string_view s);
std::string lower(std::string_view s);
/// Splits on any run of the given delimiter characters; empty tokens are dropped.
std::vector<std::string_view> split(std::string_view s, std::string_view delims = " \t\r\n");
bool starts_with_nocase(std::string_view s, std::string_view prefix);

std::optional<double> parse_double(std::string_view s);
std::optional<std::int64_t> parse_int(std::string_view s);
/// Parses exactly `count` doubles separated by whitespace or commas.
std::optional<std::vector<double>> parse_doubles(std::string_view s, std::size_t count);
/// Parses exactly `count` integers separated by whitespace or commas.
std::optional<std::vector<std::int64_t>> parse_ints(std::string_view s, std::size_t count);

}  // namespace vistf::text
