#include "engine/util/text.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>

namespace vistf::text {

std::string_view trim(std::string_view s) {
    const auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; };
    while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
    while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
    return s;
}

std::string format_g(double v, int significant) {
    char b[40];
    std::snprintf(b, sizeof b, "%.*g", significant, v);
    return b;
}

std::string lower(std::string_view s) {
    std::string out(s);
    std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return out;
}

std::vector<std::string_view> split(std::string_view s, std::string_view delims) {
    std::vector<std::string_view> out;
    std::size_t i = 0;
    while (i < s.size()) {
        const std::size_t start = s.find_first_not_of(delims, i);
        if (start == std::string_view::npos) break;
        const std::size_t end = s.find_first_of(delims, start);
        out.push_back(s.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
        i = end == std::string_view::npos ? s.size() : end;
    }
    return out;
}

bool starts_with_nocase(std::string_view s, std::string_view prefix) {
    return s.size() >= prefix.size() && lower(s.substr(0, prefix.size())) == lower(prefix);
}

std::optional<double> parse_double(std::string_view s) {
    s = trim(s);
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    if (s.empty()) return std::nullopt;
    double v = 0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
    return v;
}

std::optional<std::int64_t> parse_int(std::string_view s) {
    s = trim(s);
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    if (s.empty()) return std::nullopt;
    std::int64_t v = 0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || ptr != s.data() + s.size()) return std::nullopt;
    return v;
}

std::optional<std::vector<double>> parse_doubles(std::string_view s, std::size_t count) {
    const auto tokens = split(s, " \t\r\n,");
    if (tokens.size() != count) return std::nullopt;
    std::vector<double> out;
    for (auto t : tokens) {
        const auto v = parse_double(t);
        if (!v) return std::nullopt;
        out.push_back(*v);
    }
    return out;
}

std::optional<std::vector<std::int64_t>> parse_ints(std::string_view s, std::size_t count) {
    const auto tokens = split(s, " \t\r\n,");
    if (tokens.size() != count) return std::nullopt;
    std::vector<std::int64_t> out;
    for (auto t : tokens) {
        const auto v = parse_int(t);
        if (!v) return std::nullopt;
        out.push_back(*v);
    }
    return out;
}

}  // namespace vistf::text
