#pragma once
// The viewer's numeric settings, one table for the panels' sliders and for the script's "set"
// (and the fields of its actions): the range each accepts, so that both accept the same
// values, and what a change asks the app to do again, so that both ask the same.
#include <stdexcept>
#include <string_view>

namespace vistf::viewer {

/// What a change of a setting asks for (Requests::changed): the 3-D view drawn again, the
/// slices, the rules' enhancement, the clusters shown; none: it is read when a job starts.
enum class SettingEffect { none, view, slices, rules, clusters };

struct SettingRange {
    std::string_view name;  ///< the script's name for it
    double min, max;
    SettingEffect effect = SettingEffect::none;
};

inline constexpr SettingRange kSettingRanges[] = {
    {"elevation", -87, 87, SettingEffect::view},  // degrees: short of the poles, where the orbit flips
    {"zoom", 0.1, 50, SettingEffect::view},
    {"step", 0.1, 2.0, SettingEffect::view},      // voxels
    {"exposure", 1, 16, SettingEffect::view},     // gain
    {"threshold", 1e-8, 1e-2},       // the scale of visible structures (auto TF)
    {"prior-intensity", 0, 255},
    {"prior-sigma", 1, 100},
    {"iterations", 0, 50},
    {"overview-alpha", 0, 0.5, SettingEffect::clusters},
    {"overview-beta", 0, 0.1, SettingEffect::clusters},
    {"cluster-weight", 0.1, 10},
    {"rules-k", 0, 10, SettingEffect::rules},
    {"rules-context", 0, 1, SettingEffect::rules},
    {"rules-brush", 0.5, 30},        // radius in voxels
    {"rules-seed", 0, 1 << 30},
    {"cutoff", 1, 64},               // attention's low-pass, cycles per image
    // The clusters tab's run (the script's "cluster"), as `vistf cluster` takes them.
    {"clusters", 1, 256},            // kMaxClusters (checked in cluster_run.cpp)
    {"som", 2, 1024},                // neurons a side
    {"epochs", 1, 1000},
    {"sample", 1e-6, 1},             // of the non-background voxels
    {"cluster-seed", 0, 4294967295.0},
    {"size-floor", 0, 0.999999},     // of the clustered voxels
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
