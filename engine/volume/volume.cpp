#include "engine/volume/volume.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <limits>

namespace vistf {

double Volume::value(std::size_t i) const {
    return visit_voxels(*this, [i](const auto* p, std::size_t) { return static_cast<double>(p[i]); });
}

ValueRange value_range(const Volume& v) {
    return visit_voxels(v, [](const auto* p, std::size_t n) {
        using T = std::remove_cv_t<std::remove_pointer_t<decltype(p)>>;
        if (n == 0) return ValueRange{};
        if constexpr (std::is_floating_point_v<T>) {  // no-data (non-finite) voxels are left out
            double lo = std::numeric_limits<double>::infinity(), hi = -lo;
            for (std::size_t i = 0; i < n; ++i)
                if (std::isfinite(p[i])) {
                    lo = std::min(lo, static_cast<double>(p[i]));
                    hi = std::max(hi, static_cast<double>(p[i]));
                }
            return lo <= hi ? ValueRange{lo, hi} : ValueRange{};
        } else {
            const auto [lo, hi] = std::minmax_element(p, p + n);
            return ValueRange{static_cast<double>(*lo), static_cast<double>(*hi)};
        }
    });
}

}  // namespace vistf
