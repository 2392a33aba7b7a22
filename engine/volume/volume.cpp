#include "engine/volume/volume.hpp"

#include <algorithm>
#include <limits>

namespace vistf {

double Volume::value(std::size_t i) const {
    return visit_voxels(*this, [i](const auto* p, std::size_t) { return static_cast<double>(p[i]); });
}

ValueRange value_range(const Volume& v) {
    return visit_voxels(v, [](const auto* p, std::size_t n) {
        if (n == 0) return ValueRange{};
        const auto [lo, hi] = std::minmax_element(p, p + n);
        return ValueRange{static_cast<double>(*lo), static_cast<double>(*hi)};
    });
}

}  // namespace vistf
