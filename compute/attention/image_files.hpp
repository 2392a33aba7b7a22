#pragma once
// Stimuli and maps as image files. Maps are read as grey values in [0, 1] (16-bit PNG as
// value/65535, 8-bit images as value/255, colour images as the mean of their channels) and
// written as 16-bit grey PNG. Stimuli are read as RGB in [0, 1] (PNG, JPEG, BMP, ...).
// Unreadable files throw an InputError naming them; writes are atomic.
#include <array>
#include <filesystem>
#include <string>

#include "compute/attention/map.hpp"

namespace vistf::attention {

struct RgbImage {
    int width = 0, height = 0;
    std::vector<float> rgb;  ///< 3 per pixel, row-major, in [0, 1]
    /// 8-bit RGBA, opaque, rounded as write_rgb_png writes it.
    std::vector<std::uint8_t> to_rgba8() const;
};

Map read_grey_map(const std::filesystem::path& path);
/// The same, and `colour` says whether the channels differ at more than 1% of the pixels: a
/// colour picture rather than a grey map (e.g. a photograph given as a saliency map).
Map read_grey_map_noting_colour(const std::filesystem::path& path, bool& colour);
RgbImage read_rgb_image(const std::filesystem::path& path);
/// Values are clamped to [0, 1] and quantised to 16 bits.
void write_grey16_png(const std::filesystem::path& path, const Map& map);
/// The map on a cold-to-hot (jet) colour scale blended over the stimulus: each pixel is
/// (1 - a) * stimulus + a * colour(m) with a = `opacity` * ramp(m), so unattended parts stay
/// visible. ramp rises from 0 at the map's median to 1 at 1: a fixation map (mostly zero) is
/// blended by its value, and a saliency map, whose median is its base level, is as
/// transparent below that as a fixation map is where nobody looked.
RgbImage heat_overlay(const RgbImage& stimulus, const Map& map, double opacity = 0.7);
/// `image` (heat_overlay of `map`) with a colour bar beside it on the right: the overlay's
/// scale from the map's median (bottom, transparent) to its maximum (top), blended over grey
/// as heat_overlay blends it, with `title` and the ends labelled (when a font is found,
/// engine/render/text.hpp).
RgbImage with_colour_bar(const RgbImage& image, const Map& map, const std::string& title, double opacity = 0.7);
void write_rgb_png(const std::filesystem::path& path, const RgbImage& image);
/// `image` shrunk to `width` pixels wide (height in proportion, at least 1) by averaging the
/// area each new pixel covers; `width` at or above the image's returns it unchanged.
RgbImage shrunk_to_width(const RgbImage& image, int width);
/// `image` with every pixel of `outline` (a 0/1 map of its size, e.g. aoi_outlines) white.
RgbImage with_outline(RgbImage image, const Map& outline);
/// Jet colour of t in [0, 1]: blue, cyan, yellow, red.
std::array<float, 3> jet(double t);

}  // namespace vistf::attention
