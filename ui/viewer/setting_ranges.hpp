#pragma once
// The ranges of the viewer's numeric settings, one table for the panels' sliders and for the
// script's "set" (and the fields of its actions), so that the two accept the same values.
#include <stdexcept>
#include <string_view>

namespace vistf::viewer {

struct SettingRange {
    std::string_view name;  ///< the script's name for it
    double min, max;
};

inline constexpr SettingRange kSettingRanges[] = {
    {"elevation", -87, 87},          // degrees: short of the poles, where the orbit flips
    {"zoom", 0.1, 50},
    {"step", 0.1, 2.0},              // voxels
    {"exposure", 1, 16},             // gain
    {"threshold", 1e-8, 1e-2},       // the scale of visible structures (auto TF)
    {"prior-intensity", 0, 255},
    {"prior-sigma", 1, 100},
    {"iterations", 0, 50},
    {"overview-alpha", 0, 0.5},
    {"overview-beta", 0, 0.1},
    {"cluster-weight", 0.1, 10},
    {"rules-k", 0, 10},
    {"rules-context", 0, 1},
    {"rules-brush", 0.5, 30},        // radius in voxels
    {"rules-seed", 0, 1 << 30},
    {"cutoff", 1, 64},               // attention's low-pass, cycles per image
};

/// The range of setting `name`. A name not in the table throws (and, in a constant
/// expression, does not compile).
constexpr const SettingRange& setting_range(std::string_view name) {
    for (const SettingRange& r : kSettingRanges)
        if (r.name == name) return r;
    throw std::invalid_argument("no range for this setting");
}

/// Whether `name` is in the table.
constexpr bool has_setting_range(std::string_view name) {
    for (const SettingRange& r : kSettingRanges)
        if (r.name == name) return true;
    return false;
}

}  // namespace vistf::viewer
