#pragma once
// Field access for the JSON files vistf reads back (sessions, rule templates) that turns
// nlohmann's exceptions into InputErrors naming the file and the field.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/util/errors.hpp"

namespace vistf {

struct JsonFields {
    const nlohmann::json& j;
    const std::string& name;
    const nlohmann::json& at(const char* key) const {
        if (!j.is_object() || !j.contains(key)) throw InputError(name + ": missing \"" + key + "\"");
        return j.at(key);
    }
    double number(const char* key) const {
        const auto& v = at(key);
        if (!v.is_number() || !std::isfinite(v.get<double>())) throw InputError(name + ": \"" + key + "\" must be a finite number");
        return v.get<double>();
    }
    std::size_t count(const char* key, std::size_t hi) const {
        const auto& v = at(key);
        if (!v.is_number_unsigned() || v.get<std::uint64_t>() > hi) throw InputError(name + ": \"" + key + "\" must be an integer in 0.." + std::to_string(hi));
        return static_cast<std::size_t>(v.get<std::uint64_t>());
    }
    std::string text(const char* key) const {
        const auto& v = at(key);
        if (!v.is_string()) throw InputError(name + ": \"" + key + "\" must be a string");
        return v.get<std::string>();
    }
    std::vector<double> numbers(const char* key, std::size_t n) const {
        const auto& v = at(key);
        if (!v.is_array() || v.size() != n) throw InputError(name + ": \"" + key + "\" must be an array of " + std::to_string(n) + " numbers");
        std::vector<double> out;
        for (const auto& x : v) {
            if (!x.is_number() || !std::isfinite(x.get<double>())) throw InputError(name + ": \"" + key + "\" must hold finite numbers");
            out.push_back(x.get<double>());
        }
        return out;
    }
};

}  // namespace vistf
