#include "compute/attention/attention_pictures.hpp"

#include "engine/util/errors.hpp"

namespace vistf::attention {

RgbImage map_overlay(const RgbImage& stimulus, const Map& map, const std::string& title, std::optional<int> width) {
    if (width && (*width < 16 || *width > 100000)) throw InvalidParameter("overlay-width", *width, "16..100000");
    const RgbImage heat = heat_overlay(stimulus, map);
    return with_colour_bar(width ? shrunk_to_width(heat, *width) : heat, map, title);
}

RgbImage ranked_overlay(const RgbImage& stimulus, const Map& fixation_map, const std::vector<Aoi>& aois) {
    return with_colour_bar(with_outline(heat_overlay(stimulus, fixation_map), aoi_outlines(aois, stimulus.width, stimulus.height)), fixation_map, "fixations");
}

Map conspicuity_picture(const Map& map, int width, int height) { return min_max_normalized(resized_bilinear(map, width, height)); }

}  // namespace vistf::attention
