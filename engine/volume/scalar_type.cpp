#include "engine/volume/scalar_type.hpp"

#include <cstdint>
#include <limits>
#include <string>

#include "engine/util/text.hpp"

namespace vistf {

std::size_t scalar_size(ScalarType t) {
    switch (t) {
        case ScalarType::u8: case ScalarType::i8: return 1;
        case ScalarType::u16: case ScalarType::i16: return 2;
        case ScalarType::u32: case ScalarType::i32: case ScalarType::f32: return 4;
        case ScalarType::f64: return 8;
    }
    return 0;
}

bool is_float(ScalarType t) { return t == ScalarType::f32 || t == ScalarType::f64; }

bool is_signed(ScalarType t) {
    return t == ScalarType::i8 || t == ScalarType::i16 || t == ScalarType::i32 || is_float(t);
}

std::string_view scalar_name(ScalarType t) {
    switch (t) {
        case ScalarType::u8: return "u8";
        case ScalarType::i8: return "i8";
        case ScalarType::u16: return "u16";
        case ScalarType::i16: return "i16";
        case ScalarType::u32: return "u32";
        case ScalarType::i32: return "i32";
        case ScalarType::f32: return "f32";
        case ScalarType::f64: return "f64";
    }
    return "?";
}

std::optional<ScalarType> parse_scalar_type(std::string_view name) {
    const std::string n = text::lower(text::trim(name));
    struct Alias { const char* name; ScalarType type; };
    static const Alias aliases[] = {
        {"u8", ScalarType::u8}, {"uint8", ScalarType::u8}, {"uchar", ScalarType::u8}, {"unsigned char", ScalarType::u8},
        {"uint8_t", ScalarType::u8},
        {"i8", ScalarType::i8}, {"int8", ScalarType::i8}, {"char", ScalarType::i8}, {"signed char", ScalarType::i8},
        {"int8_t", ScalarType::i8},
        {"u16", ScalarType::u16}, {"uint16", ScalarType::u16}, {"ushort", ScalarType::u16}, {"unsigned short", ScalarType::u16},
        {"unsigned short int", ScalarType::u16}, {"uint16_t", ScalarType::u16},
        {"i16", ScalarType::i16}, {"int16", ScalarType::i16}, {"short", ScalarType::i16}, {"short int", ScalarType::i16},
        {"signed short", ScalarType::i16}, {"signed short int", ScalarType::i16}, {"int16_t", ScalarType::i16},
        {"u32", ScalarType::u32}, {"uint32", ScalarType::u32}, {"uint", ScalarType::u32}, {"unsigned int", ScalarType::u32},
        {"uint32_t", ScalarType::u32},
        {"i32", ScalarType::i32}, {"int32", ScalarType::i32}, {"int", ScalarType::i32}, {"signed int", ScalarType::i32},
        {"int32_t", ScalarType::i32},
        {"f32", ScalarType::f32}, {"float", ScalarType::f32}, {"float32", ScalarType::f32},
        {"f64", ScalarType::f64}, {"double", ScalarType::f64}, {"float64", ScalarType::f64},
    };
    for (const auto& a : aliases)
        if (n == a.name) return a.type;
    return std::nullopt;
}

double scalar_lowest(ScalarType t) {
    switch (t) {
        case ScalarType::u8: case ScalarType::u16: case ScalarType::u32: return 0;
        case ScalarType::i8: return std::numeric_limits<std::int8_t>::lowest();
        case ScalarType::i16: return std::numeric_limits<std::int16_t>::lowest();
        case ScalarType::i32: return std::numeric_limits<std::int32_t>::lowest();
        case ScalarType::f32: return std::numeric_limits<float>::lowest();
        case ScalarType::f64: return std::numeric_limits<double>::lowest();
    }
    return 0;
}

double scalar_highest(ScalarType t) {
    switch (t) {
        case ScalarType::u8: return std::numeric_limits<std::uint8_t>::max();
        case ScalarType::i8: return std::numeric_limits<std::int8_t>::max();
        case ScalarType::u16: return std::numeric_limits<std::uint16_t>::max();
        case ScalarType::i16: return std::numeric_limits<std::int16_t>::max();
        case ScalarType::u32: return std::numeric_limits<std::uint32_t>::max();
        case ScalarType::i32: return std::numeric_limits<std::int32_t>::max();
        case ScalarType::f32: return std::numeric_limits<float>::max();
        case ScalarType::f64: return std::numeric_limits<double>::max();
    }
    return 0;
}

}  // namespace vistf
