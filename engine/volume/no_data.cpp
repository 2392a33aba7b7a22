#include "engine/volume/no_data.hpp"

#include <cmath>
#include <type_traits>

namespace vistf {

std::size_t count_no_data(const Volume& v) {
    return visit_voxels(v, [](const auto* p, std::size_t n) {
        std::size_t bad = 0;
        if constexpr (std::is_floating_point_v<std::remove_cv_t<std::remove_pointer_t<decltype(p)>>>)
            for (std::size_t i = 0; i < n; ++i) bad += !std::isfinite(p[i]);
        return bad;
    });
}

std::vector<std::uint8_t> no_data_mask(const Volume& v) {
    if (count_no_data(v) == 0) return {};
    return visit_voxels(v, [](const auto* p, std::size_t n) {
        std::vector<std::uint8_t> mask(n);
        for (std::size_t i = 0; i < n; ++i) mask[i] = !std::isfinite(static_cast<double>(p[i]));
        return mask;
    });
}

std::vector<float> filled_values(const Volume& v, const std::vector<std::uint8_t>& mask) {
    std::vector<float> f(v.voxel_count());
    visit_voxels(v, [&](const auto* p, std::size_t n) {
        for (std::size_t i = 0; i < n; ++i) f[i] = static_cast<float>(p[i]);
    });
    if (mask.empty()) return f;
    const float lowest = static_cast<float>(value_range(v).min);
    const long nx = static_cast<long>(v.dims[0]), ny = static_cast<long>(v.dims[1]), nz = static_cast<long>(v.dims[2]);
    std::vector<float> out = f;
    for (long z = 0; z < nz; ++z)
        for (long y = 0; y < ny; ++y)
            for (long x = 0; x < nx; ++x) {
                const std::size_t i = v.index(x, y, z);
                if (!mask[i]) continue;
                double sum = 0;
                int count = 0;
                for (long dz = -1; dz <= 1; ++dz)
                    for (long dy = -1; dy <= 1; ++dy)
                        for (long dx = -1; dx <= 1; ++dx) {
                            const long a = x + dx, b = y + dy, c = z + dz;
                            if (a < 0 || b < 0 || c < 0 || a >= nx || b >= ny || c >= nz) continue;
                            const std::size_t j = v.index(a, b, c);
                            if (mask[j]) continue;
                            sum += f[j];
                            ++count;
                        }
                out[i] = count ? static_cast<float>(sum / count) : lowest;
            }
    return out;
}

}  // namespace vistf
