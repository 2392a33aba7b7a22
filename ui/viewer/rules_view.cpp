#include "ui/viewer/rules_view.hpp"

#include <algorithm>
#include <cmath>

#include "engine/util/errors.hpp"

namespace vistf::viewer {

namespace {

void forget_results(RulesView& v) {
    v.rules.reset();
    v.fitness_curve.clear();
    v.learning_dice = 0;
    v.found.clear();
    v.found_voxels = 0;
    v.warnings.clear();
    v.active = false;
}

}  // namespace

void begin_rules(RulesView& v, const std::array<std::size_t, 3>& dims) {
    v.dims = dims;
    v.target.assign(dims[0] * dims[1] * dims[2], 0);
    v.slices.clear();
    forget_results(v);
}

void set_axis(RulesView& v, int axis) {
    v.axis = std::clamp(axis, 0, 2);
    std::fill(v.target.begin(), v.target.end(), std::uint8_t{0});
    v.slices.clear();
}

void paint(RulesView& v, std::size_t k, double column, double row) {
    const auto [nc, nr] = slice_extent(v.dims, v.axis);
    if (k >= v.dims[static_cast<std::size_t>(v.axis)] || v.target.empty()) return;
    const double r = std::max(v.brush, 0.5);
    // The disc's bounding box, clipped to the slice (empty when the disc is off it).
    const auto i0 = static_cast<long long>(std::max(0.0, std::ceil(column - r))), j0 = static_cast<long long>(std::max(0.0, std::ceil(row - r)));
    const auto i1 = static_cast<long long>(std::min(double(nc) - 1, std::floor(column + r))), j1 = static_cast<long long>(std::min(double(nr) - 1, std::floor(row + r)));
    bool any = false;
    for (long long j = j0; j <= j1; ++j)
        for (long long i = i0; i <= i1; ++i)
            if (std::hypot(double(i) - column, double(j) - row) <= r) {
                v.target[slice_voxel(v.dims, v.axis, k, static_cast<std::size_t>(i), static_cast<std::size_t>(j))] = v.erase ? 0 : 1;
                any = true;
            }
    if (any && !v.erase && !std::binary_search(v.slices.begin(), v.slices.end(), k)) v.slices.insert(std::upper_bound(v.slices.begin(), v.slices.end(), k), k);
}

SliceLabels painted_labels(const RulesView& v) {
    if (v.slices.empty()) throw UsageError("rules: paint the target on a slice or two first (left button on the slice view; shift or erase to remove)");
    std::size_t targets = 0;
    for (const auto i : slice_voxels(v.dims, v.axis, v.slices)) targets += v.target[i];
    if (targets == 0) throw UsageError("rules: the painted slices hold no target voxel any more");
    SliceLabels l;
    l.axis = v.axis;
    l.slices = v.slices;
    l.target = v.target;
    return l;
}

void set_found(RulesView& v, std::vector<std::uint8_t> refined) {
    v.found = std::move(refined);
    v.found_voxels = static_cast<std::size_t>(std::count_if(v.found.begin(), v.found.end(), [](std::uint8_t c) { return c > 0; }));
}

std::vector<float> enhancement(const RulesView& v) { return enhancement_multiplier(v.found, v.k, v.context); }

void tint_painted(Pixels& picture, const SliceFit& fit, const RulesView& v, std::size_t k) {
    if (v.target.empty() || k >= v.dims[static_cast<std::size_t>(v.axis)]) return;
    for (std::uint32_t py = 0; py < fit.ph; ++py)
        for (std::uint32_t px = 0; px < fit.pw; ++px) {
            const auto [i, j] = voxel_of_pixel(fit, px, py);
            if (!v.target[slice_voxel(v.dims, v.axis, k, i, j)]) continue;
            const std::size_t at = (std::size_t(fit.y0 + py) * picture.width + fit.x0 + px) * 4;
            if (at + 3 >= picture.rgba.size()) continue;
            std::uint8_t* d = picture.rgba.data() + at;
            d[0] = static_cast<std::uint8_t>(std::min(255, d[0] / 2 + 128));  // half red over the grey
            d[1] = static_cast<std::uint8_t>(d[1] / 2);
            d[2] = static_cast<std::uint8_t>(d[2] / 2);
        }
}

}  // namespace vistf::viewer
