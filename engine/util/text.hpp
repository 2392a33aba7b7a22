#pragma once
// Strict text helpers for header parsing: whole-token number parsing (no trailing junk),
// splitting and trimming. Every parse function returns std::nullopt rather than guessing.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace vistf::text {

// trim and split return views into their argument. Their rvalue-string overloads are deleted:
// a view into a temporary std::string (e.g. `split(s.substr(1))`) would dangle once the full
// expression ends. Name the string first, or pass a view of storage that outlives the result.
std::string_view trim(std::string_view s);
std::string_view trim(std::string&&) = delete;
inline std::string_view trim(const char* s) { return trim(std::string_view(s)); }
std::string lower(std::string_view s);
/// `v` with `significant` significant digits, as printf's %g writes it ("0.42", "1e+30").
std::string format_g(double v, int significant);
/// Calls f(line_number, line) for each '\n'-separated line, trimmed, skipping blank lines and
/// '#' comments; line numbers are 1-based, for messages.
template <class F>
void for_each_content_line(std::string_view t, F&& f) {
    std::size_t pos = 0, line_no = 0;
    while (pos < t.size()) {
        auto end = t.find('\n', pos);
        if (end == std::string_view::npos) end = t.size();
        const std::string_view line = trim(t.substr(pos, end - pos));
        pos = end + 1;
        ++line_no;
        if (!line.empty() && line[0] != '#') f(line_no, line);
    }
}

/// Splits on any run of the given delimiter characters; empty tokens are dropped.
std::vector<std::string_view> split(std::string_view s, std::string_view delims = " \t\r\n");
std::vector<std::string_view> split(std::string&&, std::string_view = {}) = delete;
inline std::vector<std::string_view> split(const char* s, std::string_view delims = " \t\r\n") { return split(std::string_view(s), delims); }
bool starts_with_nocase(std::string_view s, std::string_view prefix);

std::optional<double> parse_double(std::string_view s);
std::optional<std::int64_t> parse_int(std::string_view s);
/// Parses exactly `count` doubles separated by whitespace or commas.
std::optional<std::vector<double>> parse_doubles(std::string_view s, std::size_t count);
/// Parses exactly `count` integers separated by whitespace or commas.
std::optional<std::vector<std::int64_t>> parse_ints(std::string_view s, std::size_t count);

}  // namespace vistf::text
