#include "compute/rules/slice_labels.hpp"

#include <algorithm>
#include <cmath>

#include "engine/render/image_io.hpp"
#include "engine/util/errors.hpp"
#include "engine/util/text.hpp"

namespace vistf {

namespace {

void check_slices(const std::array<std::size_t, 3>& dims, int axis, std::vector<std::size_t>& slices, const std::string& name) {
    if (axis < 0 || axis > 2) throw InvalidParameter("axis", axis, "x, y or z");
    if (slices.empty()) throw UsageError("--slices names no slice");
    std::sort(slices.begin(), slices.end());
    if (std::adjacent_find(slices.begin(), slices.end()) != slices.end()) throw UsageError("--slices names a slice twice");
    if (slices.back() >= dims[axis])
        throw InputError(name + ": slice " + std::to_string(slices.back()) + " is outside the grid (" + std::to_string(dims[axis]) + " slices along " +
                         "xyz"[axis] + ")");
}

void check_targets(const SliceLabels& l, const std::array<std::size_t, 3>& dims, const std::string& name) {
    for (const auto i : slice_voxels(dims, l.axis, l.slices))
        if (l.target[i]) return;
    throw InputError(name + ": the labelled slices hold no target voxel");
}

}  // namespace

std::array<std::size_t, 2> slice_extent(const std::array<std::size_t, 3>& d, int axis) {
    return axis == 0 ? std::array{d[1], d[2]} : axis == 1 ? std::array{d[0], d[2]} : std::array{d[0], d[1]};
}

std::size_t slice_voxel(const std::array<std::size_t, 3>& d, int axis, std::size_t k, std::size_t c, std::size_t r) {
    if (axis == 0) return k + d[0] * (c + d[1] * r);
    if (axis == 1) return c + d[0] * (k + d[1] * r);
    return c + d[0] * (r + d[1] * k);
}

std::vector<std::uint32_t> slice_voxels(const std::array<std::size_t, 3>& d, int axis, const std::vector<std::size_t>& slices) {
    std::vector<std::uint32_t> out;
    const auto [w, h] = slice_extent(d, axis);
    for (const auto k : slices)
        for (std::size_t r = 0; r < h; ++r)
            for (std::size_t c = 0; c < w; ++c) out.push_back(static_cast<std::uint32_t>(slice_voxel(d, axis, k, c, r)));
    std::sort(out.begin(), out.end());
    return out;
}

SliceLabels labels_from_volume(const Volume& mask, int axis, std::vector<std::size_t> slices, std::optional<double> target_value, const std::string& name) {
    check_slices(mask.dims, axis, slices, name);
    SliceLabels l;
    l.axis = axis;
    l.slices = std::move(slices);
    l.target.resize(mask.voxel_count());
    for (std::size_t i = 0; i < l.target.size(); ++i) {
        const double v = mask.value(i);
        l.target[i] = target_value ? v == *target_value : v != 0;
    }
    check_targets(l, mask.dims, name);
    return l;
}

SliceLabels labels_from_pngs(const std::array<std::size_t, 3>& dims, int axis, std::vector<std::size_t> slices, const std::vector<std::filesystem::path>& pngs) {
    const std::vector<std::size_t> given = slices;  // the PNGs are in the order the slices were given
    check_slices(dims, axis, slices, pngs.empty() ? "--labels" : pngs.front().string());
    if (pngs.size() != given.size())
        throw UsageError("--labels names " + std::to_string(pngs.size()) + " PNG masks for " + std::to_string(given.size()) + " --slices; give one per slice");
    SliceLabels l;
    l.axis = axis;
    l.slices = std::move(slices);
    l.target.assign(dims[0] * dims[1] * dims[2], 0);
    const auto [w, h] = slice_extent(dims, axis);
    for (std::size_t s = 0; s < pngs.size(); ++s) {
        std::uint32_t pw = 0, ph = 0;
        const auto rgba = read_png_rgba(pngs[s], pw, ph);
        if (pw != w || ph != h)
            throw InputError(pngs[s].string() + ": " + std::to_string(pw) + "x" + std::to_string(ph) + " pixels, but a slice normal to " + "xyz"[axis] +
                             " is " + std::to_string(w) + "x" + std::to_string(h));
        for (std::size_t r = 0; r < h; ++r)
            for (std::size_t c = 0; c < w; ++c) {
                const std::uint8_t* px = rgba.data() + 4 * (r * w + c);
                l.target[slice_voxel(dims, axis, given[s], c, r)] = (px[0] | px[1] | px[2]) != 0 && px[3] != 0;
            }
    }
    check_targets(l, dims, pngs.front().string());
    return l;
}

namespace {

// The first and last slice normal to `axis` holding a target voxel; lo > hi when there is none.
std::pair<std::size_t, std::size_t> target_extent(const std::vector<std::uint8_t>& target, const std::array<std::size_t, 3>& dims, int axis) {
    std::size_t lo = dims[axis], hi = 0;
    for (std::size_t i = 0; i < target.size(); ++i)
        if (target[i]) {
            const std::size_t c[3] = {i % dims[0], (i / dims[0]) % dims[1], i / (dims[0] * dims[1])};
            lo = std::min(lo, c[axis]);
            hi = std::max(hi, c[axis]);
        }
    return {lo, hi};
}

}  // namespace

std::vector<std::uint8_t> target_of(const Volume& mask, std::optional<double> target_value) {
    std::vector<std::uint8_t> t(mask.voxel_count());
    for (std::size_t i = 0; i < t.size(); ++i) t[i] = target_value ? mask.value(i) == *target_value : mask.value(i) != 0;
    return t;
}

std::size_t middle_slice_of(const std::vector<std::uint8_t>& target, const std::array<std::size_t, 3>& dims, int axis) {
    const auto [lo, hi] = target_extent(target, dims, axis);
    return lo <= hi ? (lo + hi) / 2 : dims[axis] / 2;
}

std::vector<std::size_t> slices_through_target(const std::vector<std::uint8_t>& target, const std::array<std::size_t, 3>& dims, int axis, const std::string& name) {
    const auto [lo, hi] = target_extent(target, dims, axis);
    if (lo > hi) throw InputError(name + ": no target voxel");
    std::vector<std::size_t> s;
    for (const double f : {0.25, 0.5, 0.75}) {
        const auto k = lo + static_cast<std::size_t>(std::lround(f * static_cast<double>(hi - lo)));
        if (s.empty() || s.back() != k) s.push_back(k);
    }
    return s;
}

}  // namespace vistf
