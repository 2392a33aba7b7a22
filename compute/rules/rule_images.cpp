#include "compute/rules/rule_images.hpp"

#include <algorithm>

namespace vistf {

namespace {

RgbaImage blank(const std::array<std::size_t, 3>& dims, int axis) {
    const auto [w, h] = slice_extent(dims, axis);
    RgbaImage img;
    img.width = static_cast<std::uint32_t>(w);
    img.height = static_cast<std::uint32_t>(h);
    img.rgba.assign(4 * w * h, 1.0f);
    return img;
}

void set(RgbaImage& img, std::size_t c, std::size_t r, std::array<float, 3> rgb) {
    float* px = img.rgba.data() + 4 * (r * img.width + c);
    px[0] = rgb[0];
    px[1] = rgb[1];
    px[2] = rgb[2];
}

}  // namespace

RgbaImage slice_with_outline(const std::vector<float>& values, const std::array<std::size_t, 3>& dims, int axis, std::size_t k, float lo, float hi,
                             const std::vector<std::uint8_t>& mask, std::array<float, 3> rgb) {
    RgbaImage img = blank(dims, axis);
    const std::size_t w = img.width, h = img.height;
    const float span = hi > lo ? hi - lo : 1.0f;
    auto in = [&](std::size_t c, std::size_t r) { return mask[slice_voxel(dims, axis, k, c, r)] != 0; };
    for (std::size_t r = 0; r < h; ++r)
        for (std::size_t c = 0; c < w; ++c) {
            const float g = std::clamp((values[slice_voxel(dims, axis, k, c, r)] - lo) / span, 0.0f, 1.0f);
            set(img, c, r, {g, g, g});
            if (in(c, r) && (c == 0 || r == 0 || c + 1 == w || r + 1 == h || !in(c - 1, r) || !in(c + 1, r) || !in(c, r - 1) || !in(c, r + 1)))
                set(img, c, r, rgb);
        }
    return img;
}

RgbaImage slice_counts(const std::vector<std::uint8_t>& counts, const std::array<std::size_t, 3>& dims, int axis, std::size_t k, int max_count) {
    RgbaImage img = blank(dims, axis);
    for (std::size_t r = 0; r < img.height; ++r)
        for (std::size_t c = 0; c < img.width; ++c) {
            const float x = std::clamp(static_cast<float>(counts[slice_voxel(dims, axis, k, c, r)]) / static_cast<float>(std::max(max_count, 1)), 0.0f, 1.0f);
            // black -> red -> yellow -> white
            set(img, c, r, {std::min(1.0f, 3 * x), std::clamp(3 * x - 1, 0.0f, 1.0f), std::clamp(3 * x - 2, 0.0f, 1.0f)});
        }
    return img;
}

}  // namespace vistf
