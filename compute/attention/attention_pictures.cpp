#include "compute/attention/attention_pictures.hpp"

#include <filesystem>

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

std::vector<std::pair<std::string, RgbImage>> ranked_overlays(const Ranking& ranking, const std::vector<Aoi>& aois) {
    std::vector<std::pair<std::string, RgbImage>> out;
    for (const auto& im : ranking.images)
        out.emplace_back(std::filesystem::path(im.path).stem().string() + "_attention.png", ranked_overlay(im.stimulus, im.fixation_map, aois));
    return out;
}

Map conspicuity_at_image_size(const Map& map, int width, int height) { return min_max_normalized(resized_bilinear(map, width, height)); }

std::vector<std::pair<std::string, Map>> conspicuity_maps(const IttiKochMaps& maps, int width, int height) {
    return {{"_intensity.png", conspicuity_at_image_size(maps.intensity, width, height)},
            {"_color.png", conspicuity_at_image_size(maps.color, width, height)},
            {"_orientation.png", conspicuity_at_image_size(maps.orientation, width, height)}};
}

}  // namespace vistf::attention
