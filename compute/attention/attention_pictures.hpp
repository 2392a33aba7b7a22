#pragma once
// The pictures the attention commands write beside their maps, one definition for every front
// end: a map on a cold-to-hot scale over its stimulus with a labelled colour bar, a ranked
// image's overlay with its areas of interest outlined, and a conspicuity map at the image's size.
#include <optional>
#include <utility>
#include <string>
#include <vector>

#include "compute/attention/aoi.hpp"
#include "compute/attention/image_files.hpp"
#include "compute/attention/itti_koch.hpp"
#include "compute/attention/map.hpp"
#include "compute/attention/ranking.hpp"

namespace vistf::attention {

/// `map` blended over `stimulus` with a colour bar titled `title`. `width` (16..100000 pixels)
/// shrinks the overlay before the bar is added, so that the bar's labels stay legible.
RgbImage map_overlay(const RgbImage& stimulus, const Map& map, const std::string& title, std::optional<int> width = std::nullopt);

/// `vistf attention rank --overlays`' picture: the fixation map over the image, the areas of
/// interest outlined in white (what was scored), and the colour bar.
RgbImage ranked_overlay(const RgbImage& stimulus, const Map& fixation_map, const std::vector<Aoi>& aois);

/// `vistf attention rank --overlays DIR`'s pictures, each with its file name in DIR
/// (NAME_attention.png for image NAME.png), in the ranking's input order.
std::vector<std::pair<std::string, RgbImage>> ranked_overlays(const Ranking& ranking, const std::vector<Aoi>& aois);

/// A conspicuity map (at its pyramid level) resized to width x height and scaled to [0, 1].
Map conspicuity_at_image_size(const Map& map, int width, int height);
/// `vistf attention saliency --conspicuity`'s maps so, each with the suffix that replaces
/// SAL.png's ".png": "_intensity.png", "_color.png", "_orientation.png".
std::vector<std::pair<std::string, Map>> conspicuity_maps(const IttiKochMaps& maps, int width, int height);

}  // namespace vistf::attention
